// `hrad sweep CONFIG.json --out DIR`: the command-line wiring of the sweep.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace hrad {

struct SweepArgs {
  std::string config, out;
  bool retry_failed = false, force = false, dry_run = false, quiet = false;
};

CLI::App* AddSweepCommand(CLI::App& app, SweepArgs* args);
// Exit status: 0 done (failed runs are results, recorded), 2 bad config or directory,
// 130 interrupted (rerun to resume).
int RunSweepCommand(const SweepArgs& args);

}  // namespace hrad
