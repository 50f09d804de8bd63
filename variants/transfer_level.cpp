// Transfer-level parallelism (the paper's Algorithm 2, section 4.1): every worker takes
// (emitter, receiver) transfers from the scheduler: the paper's shared task manager, deques
// with stealing, or oneTBB (--scheduler).
#include "variants/registry.h"
#include "variants/run_common.h"

namespace hrad {
namespace {

class TransferLevel final : public Variant {
 public:
  std::string_view Name() const override { return "transfer"; }
  VariantStats Solve(Solver& core, const VariantOptions& options, Probe& probe) override {
    const std::unique_ptr<Scheduler> scheduler = MakeScheduler(options, Name());
    const RunStart start;
    InitializeCore(core);
    SharedState state(core, options);
    Arenas arenas = Arenas::Make(options.arena, options.threads);
    std::vector<Worker> workers = MakeWorkers(core, options, arenas.per_worker);
    std::vector<WorkerCounters> counters;
    ProgressClock clock(start.time);
    SchedulerStats scheduled;
    TransferRun run{state, workers, counters, probe, clock, scheduled};
    const int64_t shots = scheduler->RunTransfers(run);
    VariantStats stats = FinishRun(state, workers, counters, arenas, shots, start);
    stats.scheduler = scheduled;
    return stats;
  }
};

HRAD_REGISTER_VARIANT(TransferLevel, "transfer");

}  // namespace
}  // namespace hrad
