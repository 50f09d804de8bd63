// `hrad sweep CONFIG.json --out DIR`: the command-line wiring of the sweep.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "bench/slurm_jobs.h"

namespace hrad {

struct SweepArgs {
  std::string config, out;
  bool retry_failed = false, force = false, dry_run = false, quiet = false;
  bool slurm = false, status = false, merge = false;
  SlurmOptions slurm_options;
};

CLI::App* AddSweepCommand(CLI::App& app, SweepArgs* args);
// Exit status: 0 done (failed runs are results, recorded), 2 bad config or directory,
// 130 interrupted (rerun to resume); with --slurm, 1 when sbatch or Slurm fails.
int RunSweepCommand(const SweepArgs& args);

// `hrad sweep-task DIR --submission N [--index I]`: one Slurm array task (the scripts that
// `sweep --slurm` writes call it).
struct SweepTaskArgs {
  std::string dir;
  int submission = 0, index = -1;
};
CLI::App* AddSweepTaskCommand(CLI::App& app, SweepTaskArgs* args);
int RunSweepTaskCommand(const SweepTaskArgs& args);

}  // namespace hrad
