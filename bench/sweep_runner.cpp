// The sweep loop: resume, run, record, summarize.
#include "bench/sweep_runner.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/cachegrind.h"
#include "bench/child_process.h"
#include "bench/machine_load.h"
#include "bench/sweep_progress.h"
#include "bench/sweep_summary.h"
#include "bench/topology.h"
#include "solver/check.h"

namespace hrad {
namespace {

using nlohmann::json;

std::atomic<bool> g_stop{false};

void OnStopSignal(int) { g_stop.store(true); }

// SIGINT and SIGTERM stop the sweep between (or inside) runs; restored on scope exit.
class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

}  // namespace

json SweepOutcome::ToJson() const {
  const double overhead = wall_seconds - child_wall_seconds;
  return {{"ran", ran},
          {"ok", ok},
          {"failed", failed},
          {"skipped", skipped},
          {"interrupted", interrupted},
          {"wall_seconds", wall_seconds},
          {"child_wall_seconds", child_wall_seconds},
          {"overhead_seconds", overhead},
          {"overhead_share", wall_seconds > 0 ? overhead / wall_seconds : 0.0}};
}

PlannedRunOutcome RunPlannedRun(const SweepPlan& plan, int index, SweepStore& store,
                                const std::string& hrad, const CachegrindSetup* cachegrind,
                                const std::atomic<bool>* stop, const std::function<void()>& tick,
                                const json& extra) {
  const PlannedRun& planned = plan.runs[index];
  const SweepSetting& s = plan.settings[planned.setting];
  PlannedRunOutcome out;
  // A cachegrind run without cachegrind (the caller's check) would time the plain solve.
  HRAD_CHECK(!planned.cachegrind || cachegrind != nullptr);
  const std::string result_path = store.ScratchPath(planned.id, "json");
  std::vector<std::string> solve = {hrad};
  for (const std::string& a : s.SolveArgs()) solve.push_back(a);
  solve.insert(solve.end(), {"--json", result_path, "-q"});
  const std::string cg_out = store.ScratchPath(planned.id, "cachegrind.out");
  const std::vector<std::string> argv =
      planned.cachegrind ? CachegrindCommand(*cachegrind, cg_out, solve) : solve;
  const double limit = planned.cachegrind ? s.cachegrind_time_limit_seconds : s.time_limit_seconds;

  const std::string started = UtcTimestamp();
  const MachineSample before = SampleMachine();
  const ChildResult child = RunChild(argv, limit, stop, tick);
  const MachineSample after = SampleMachine();
  out.wall_seconds = child.wall_seconds;
  if (child.interrupted) {
    store.ClearScratch(planned.id);
    out.interrupted = true;
    return out;
  }
  const MachineLoad load = LoadBetween(before, after, child.cpu_seconds, child.wall_seconds);

  std::string reason = child.ok() ? "" : child.Reason();
  json run = json::object();
  if (child.ok()) {
    if (std::optional<json> result = ReadJsonFile(result_path))
      run = std::move(*result);
    else
      reason = "exit status 0 but no readable result JSON";
  }
  if (reason.empty() && planned.cachegrind) {
    std::string why;
    if (std::optional<json> cg = ParseCachegrindOut(cg_out, &why)) {
      (*cg)["caches"] = cachegrind->caches;
      run["cachegrind"] = *cg;
    } else {
      reason = why;
    }
  }
  const bool ok = reason.empty();
  json sweep = {{"id", planned.id},
                {"setting", s.id},
                {"repetition", planned.repetition},
                {"cachegrind", planned.cachegrind},
                {"status", ok ? "ok" : "failed"},
                {"command", QuotedCommand(argv)},
                {"started_at", started},
                {"process_wall_seconds", child.wall_seconds},
                {"child_cpu_seconds", child.cpu_seconds},
                {"time_limit_seconds", limit},
                {"load", load.ToJson()}};
  if (!ok) {
    sweep["reason"] = reason;
    sweep["exit_code"] = child.exit_code;
    sweep["signal"] = child.signal;
    sweep["timed_out"] = child.timed_out;
    sweep["stderr_tail"] = child.stderr_tail;
  }
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  sweep["host"] = host;
  static const std::string machine = MachineClass(TopologyJson());
  sweep["machine"] = machine;
  for (const auto& [key, value] : extra.items()) sweep[key] = value;
  run["sweep"] = sweep;
  store.WriteRun(planned.id, run);
  store.ClearScratch(planned.id);
  out.ok = ok;
  out.what = ok ? "ok" : "FAILED (" + reason + ")";
  if (ok && load.under_load) out.what += ", under load";
  out.reason = reason;
  return out;
}

SweepOutcome RunSweep(const SweepPlan& plan, SweepStore& store, const SweepRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepOutcome outcome;
  json notes = json::array();
  std::vector<int> pending;
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    const RunState state = store.StateOf(plan.runs[i].id);
    if (state == RunState::kDone || (state == RunState::kFailed && !options.retry_failed)) continue;
    pending.push_back(int(i));
  }
  SweepProgress progress(plan, pending, options.quiet);
  for (const std::string& n : store.notes()) progress.Note("sweep: " + n);
  const int kept = int(plan.runs.size() - pending.size());
  if (kept > 0)
    progress.Note("sweep: " + std::to_string(kept) + " of " + std::to_string(plan.runs.size()) +
                  " runs already in " + store.dir() +
                  " (failed ones are redone with --retry-failed)");
  std::optional<CachegrindSetup> cachegrind;
  StopSignals signals;
  for (int index : pending) {
    if (g_stop.load()) break;
    const PlannedRun& planned = plan.runs[index];
    if (planned.cachegrind) {
      if (!cachegrind) cachegrind = FindCachegrind();
      if (!cachegrind->available) {
        const std::string note = "cachegrind runs skipped: " + cachegrind->why;
        if (notes.empty() || notes.back() != note) {
          notes.push_back(note);
          progress.Note("sweep: " + note);
        }
        ++outcome.skipped;
        progress.Finish(index, true, 0, "skipped");
        continue;
      }
    }
    progress.Start(index);
    const PlannedRunOutcome r =
        RunPlannedRun(plan, index, store, options.hrad, planned.cachegrind ? &*cachegrind : nullptr,
                      &g_stop, [&] { progress.Tick(); });
    if (r.interrupted) {
      outcome.interrupted = true;
      progress.Note("sweep: interrupted; " + planned.id + " not recorded (rerun to resume)");
      break;
    }
    ++outcome.ran;
    outcome.child_wall_seconds += r.wall_seconds;
    const bool ok = r.ok;
    ok ? ++outcome.ok : ++outcome.failed;
    progress.Finish(index, ok, r.wall_seconds, r.what);
  }
  progress.Done();
  if (g_stop.load()) outcome.interrupted = true;
  json summary = SummarizeSweep(plan, ReadRuns(store.dir()));
  for (const json& n : notes) summary["notes"].push_back(n);
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["this_invocation"] = outcome.ToJson();
  store.WriteSummary(summary);
  return outcome;
}

}  // namespace hrad
