// Runs a sweep's plan: one child `hrad solve … --json` per run, with its time limit; a crash,
// a hang or a nonzero exit is recorded as a failed run and the sweep goes on.
#pragma once

#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/cachegrind.h"
#include "bench/sweep_plan.h"
#include "bench/sweep_store.h"

namespace hrad {

struct SweepRunOptions {
  bool retry_failed = false;
  bool quiet = false;
  std::string hrad;  // the binary the children run (this one)
};

struct SweepOutcome {
  int ran = 0, ok = 0, failed = 0, skipped = 0;
  bool interrupted = false;       // SIGINT or SIGTERM: the run in flight was killed, not recorded
  double wall_seconds = 0;        // this invocation, summary included
  double child_wall_seconds = 0;  // summed over the children it ran
  nlohmann::json ToJson() const;  // with the sweep's own overhead share
};

// One planned run: its child `hrad solve` (under cachegrind when planned so: `cachegrind`
// must then be given and available), its run JSON written whole into the store, with the
// "sweep" section (status, command, times, load, the host's name) and `extra`'s keys added
// to it. Interrupted through `stop`: nothing recorded.
struct PlannedRunOutcome {
  bool ok = false, interrupted = false;
  double wall_seconds = 0;
  std::string what;    // "ok", "ok, under load", "FAILED (reason)"
  std::string reason;  // why it failed; "" when ok
};
PlannedRunOutcome RunPlannedRun(const SweepPlan& plan, int index, SweepStore& store,
                                const std::string& hrad, const CachegrindSetup* cachegrind,
                                const std::atomic<bool>* stop,
                                const std::function<void()>& tick = {},
                                const nlohmann::json& extra = nlohmann::json::object());

// Runs every planned run the store does not hold yet (or holds as failed, with
// retry_failed), then writes DIR/summary.json.
SweepOutcome RunSweep(const SweepPlan& plan, SweepStore& store, const SweepRunOptions& options);

}  // namespace hrad
