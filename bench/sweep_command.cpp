// The sweep subcommand.
#include "bench/sweep_command.h"

#include <unistd.h>

#include <cstdio>

#include "bench/child_process.h"
#include "bench/sweep_config.h"
#include "bench/sweep_plan.h"
#include "bench/sweep_runner.h"
#include "bench/sweep_slurm.h"
#include "bench/sweep_store.h"
#include "bench/sweep_summary.h"

namespace hrad {
namespace {

int DryRun(const SweepPlan& plan, const nlohmann::json& plan_json, const SweepArgs& args) {
  const std::optional<nlohmann::json> old = ReadPlan(args.out);
  if (old && old->value("config_hash", "") != plan_json["config_hash"])
    std::printf("note: %s holds a sweep of another config; running needs --force\n",
                args.out.c_str());
  const std::map<std::string, nlohmann::json> runs = ReadRuns(args.out);
  int todo = 0;
  for (const PlannedRun& r : plan.runs) {
    const auto it = runs.find(r.id);
    const RunState state = it == runs.end() ? RunState::kMissing : StateOfRun(it->second);
    const bool run =
        state == RunState::kMissing || (state == RunState::kFailed && args.retry_failed);
    todo += run;
    std::string cmd = "hrad";
    for (const std::string& a : plan.settings[r.setting].SolveArgs()) cmd += " " + a;
    std::printf("%-8s %s%s\n    %s\n",
                state == RunState::kDone     ? "done"
                : state == RunState::kFailed ? "failed"
                                             : "to-run",
                r.id.c_str(), r.cachegrind ? " (under cachegrind)" : "", cmd.c_str());
  }
  std::printf("%zu configurations, %zu runs, %d to run\n", plan.settings.size(), plan.runs.size(),
              todo);
  return 0;
}

}  // namespace

CLI::App* AddSweepCommand(CLI::App& app, SweepArgs* args) {
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a matrix of solves (scenes x variants x mechanisms x threads x repetitions)");
  cmd->add_option("config", args->config, "Sweep config (JSON; README \"Sweeps\")")->required();
  cmd->add_option("--out", args->out, "Sweep directory: plan.json, runs/, summary.json")
      ->required();
  cmd->add_flag("--retry-failed", args->retry_failed, "Run the failed runs again on resume");
  cmd->add_flag("--force", args->force,
                "Use a directory holding another config's sweep (runs that still match are kept)");
  cmd->add_flag("--dry-run", args->dry_run, "List the runs and their state; write nothing");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->add_flag("--slurm", args->slurm,
                "Submit the runs still to do as Slurm job arrays (one per thread count); "
                "prints the job ids");
  cmd->add_option("--partition", args->slurm_options.partition, "Slurm partition (--slurm)");
  cmd->add_option("--time", args->slurm_options.time,
                  "Slurm time limit per task (--slurm; default: the runs' limit + 2 min)");
  cmd->add_option("--account", args->slurm_options.account, "Slurm account (--slurm)");
  cmd->add_flag("--exclusive", args->slurm_options.exclusive,
                "A whole node per task, for clean timings (--slurm)");
  cmd->add_option("--sbatch-arg", args->slurm_options.sbatch_args,
                  "One more #SBATCH line, e.g. --sbatch-arg=--constraint=skylake (repeatable)");
  cmd->add_option("--task-prologue", args->slurm_options.prologue,
                  "A shell line each task runs first, e.g. 'module load gcc/12' (repeatable)");
  cmd->add_flag("--status", args->status,
                "What is done, failed (with Slurm's state and the log's tail), running, pending");
  cmd->add_flag("--merge", args->merge, "Write summary.json from the runs there now");
  return cmd;
}

CLI::App* AddSweepTaskCommand(CLI::App& app, SweepTaskArgs* args) {
  CLI::App* cmd = app.add_subcommand(
      "sweep-task", "One Slurm array task of a sweep (the scripts of sweep --slurm run it)");
  cmd->add_option("dir", args->dir, "The sweep directory")->required();
  cmd->add_option("--submission", args->submission, "Which slurm/submit-N.json")->required();
  cmd->add_option("--index", args->index, "The task (default: $SLURM_ARRAY_TASK_ID)");
  return cmd;
}

int RunSweepTaskCommand(const SweepTaskArgs& args) {
  return RunSlurmTask(args.dir, args.submission, args.index);
}

int RunSweepCommand(const SweepArgs& args) {
  try {
    const int nproc = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
    const SweepConfig config = LoadSweepConfig(args.config, nproc > 0 ? nproc : 1);
    const SweepPlan plan = ExpandPlan(config);
    const nlohmann::json plan_json = PlanJson(config, plan);
    if (args.dry_run) return DryRun(plan, plan_json, args);
    if (args.slurm + args.status + args.merge > 1)
      throw SweepConfigError("give one of --slurm, --status, --merge");
    if (!args.slurm && args.slurm_options.Given())
      throw SweepConfigError(
          "--partition, --time, --account, --exclusive, --sbatch-arg and --task-prologue go "
          "with --slurm");
    if (args.slurm)
      if (const std::string why = SlurmInputProblem(args.out, args.slurm_options); !why.empty())
        throw SweepConfigError(why);
    if (args.status || args.merge) {
      const std::optional<nlohmann::json> old = ReadPlan(args.out);
      if (!old) throw SweepStoreError("'" + args.out + "' holds no sweep (no plan.json)");
      if (old->value("config_hash", "") != plan_json["config_hash"] && !args.force)
        throw SweepStoreError("'" + args.out + "' holds a sweep of another config (hash " +
                              old->value("config_hash", "") + ", now " +
                              plan_json["config_hash"].get<std::string>() + ")");
      if (args.status) return PrintSweepStatus(args.out, plan);
      SweepStore store = SweepStore::OpenForTask(args.out);
      const nlohmann::json summary = SummarizeSweep(plan, ReadRuns(args.out));
      store.WriteSummary(summary);
      std::printf("%s/summary.json: %d ok, %d failed, %d missing of %d runs\n", args.out.c_str(),
                  summary["runs"]["ok"].get<int>(), summary["runs"]["failed"].get<int>(),
                  summary["runs"]["missing"].get<int>(), summary["runs"]["planned"].get<int>());
      return 0;
    }
    if (args.slurm) {
      // Kept open (locked) while submitting; tmp/ and temp files are the tasks' own.
      SweepStore store = SweepStore::Open(args.out, plan_json, args.force, /*tidy=*/false);
      SubmitSweep(args.out, plan, SelfExecutable(), args.slurm_options, args.retry_failed,
                  args.quiet);
      return 0;
    }
    // A local sweep would run the same pending runs and empty tmp/ under live Slurm tasks.
    std::string slurm_error;
    if (const int live = LiveSlurmTasks(args.out, &slurm_error); live != 0)
      throw SweepStoreError("'" + args.out + "' has Slurm tasks " +
                            (live > 0 ? std::to_string(live) + " still queued or running"
                                      : "whose state Slurm cannot tell (" + slurm_error + ")") +
                            ": wait for them (--status), or scancel them, before sweeping it here");
    SweepStore store = SweepStore::Open(args.out, plan_json, args.force);
    SweepRunOptions options;
    options.retry_failed = args.retry_failed;
    options.quiet = args.quiet;
    options.hrad = SelfExecutable();
    const SweepOutcome o = RunSweep(plan, store, options);
    if (!args.quiet && o.interrupted) {
      std::fprintf(stderr,
                   "sweep: interrupted after %d runs (%d failed); the same command resumes\n",
                   o.ran, o.failed);
    } else if (!args.quiet) {
      std::fprintf(
          stderr,
          "sweep: %d runs done now (%d failed, %d skipped) in %.1f s, children %.1f s: "
          "the sweep's own share %.2f %%; %s/summary.json\n",
          o.ran, o.failed, o.skipped, o.wall_seconds, o.child_wall_seconds,
          o.wall_seconds > 0 ? 100 * (o.wall_seconds - o.child_wall_seconds) / o.wall_seconds : 0.0,
          args.out.c_str());
    }
    return o.interrupted ? 130 : 0;
  } catch (const SweepConfigError& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  } catch (const SweepStoreError& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  } catch (const SlurmError& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace hrad
