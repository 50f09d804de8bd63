// The sequential variant: Algorithm 1 on the calling thread, the reference for the others.
#include <stdexcept>

#include "variants/registry.h"

namespace hrad {
namespace {

class Sequential final : public Variant {
 public:
  std::string_view Name() const override { return "sequential"; }
  VariantStats Solve(Solver& core, const VariantOptions& options, Probe& probe) override {
    if (const std::string why = SchedulerRefuses(options.scheduler, "sequential"); !why.empty())
      throw std::invalid_argument(why);
    VariantStats stats;
    stats.scheduler.runtime_concurrency = 1;
    stats.workers.resize(1);
    WorkerCounters& w = stats.workers[0];
    SetCurrentWorkerCounters(&w);
    probe.OnWorkerStart(0);
    w.start_cycles = ReadCycles();
    w.StartClock(w.start_cycles);
    stats.solve = RunShooting(core, [&](const ShootingProgress& p) { probe.OnProgress(p); });
    w.stop_cycles = ReadCycles();
    w.SwitchPhase(Phase::kScheduling, w.stop_cycles);
    stats.begin_cycles = w.start_cycles;
    stats.end_cycles = w.stop_cycles;
    w.busy_cycles = w.stop_cycles - w.start_cycles;
    probe.OnWorkerStop(0);
    SetCurrentWorkerCounters(nullptr);
    stats.memory = core.allocator().Stats();
    return stats;
  }
};

HRAD_REGISTER_VARIANT(Sequential, "sequential");

}  // namespace
}  // namespace hrad
