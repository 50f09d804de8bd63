// Element-level parallelism (the paper's section 3.2, third granularity): transfers run one
// at a time in sequential order, and all workers cooperate inside each one over element
// pairs. Worker 0 expands the top of the transfer's refinement into disjoint receiver
// subtrees; every worker then refines some of them from its own copy of the emitter.
#include <atomic>
#include <barrier>

#include "variants/registry.h"
#include "variants/run_common.h"

namespace hrad {
namespace {

class ElementLevel final : public Variant {
 public:
  std::string_view Name() const override { return "element"; }
  VariantStats Solve(Solver& core, const VariantOptions& options, Probe& probe) override {
    MakeScheduler(options, Name());  // transfers in sequential order: the paper's alone
    const RunStart start;
    InitializeCore(core);
    SharedState state(core, options);
    Arenas arenas = Arenas::Make(options.arena, options.threads);
    std::vector<Worker> workers = MakeWorkers(core, options, arenas.per_worker);
    std::vector<WorkerCounters> counters;
    ProgressClock clock(start.time);
    const int n = options.threads;

    // Shared between the phases of one transfer; written by worker 0 between barriers.
    std::vector<Solver::ElementPair> pairs;
    std::atomic<size_t> next_pair{0};
    int emitter = -1, receiver = -1;
    int64_t shot = -1, shots = 0;
    bool done = false;
    std::vector<int> receivers;
    size_t next_receiver = 0;
    std::barrier<> phase(n);

    // Worker 0's step between transfers: finish the last one, prepare the next. A transfer
    // with too few pairs to share runs on worker 0 at once: a barrier per tiny transfer
    // would cost more than the transfer.
    auto finish = [&](const Rgb& incident) {
      core.RecordIncident(receiver, incident);
      core.PushPull(receiver, core.root(receiver));
      state.list().Update(receiver, core.UnshotPower(receiver, core.root(receiver)));
      receiver = -1;
    };
    auto advance = [&](Worker& w) {
      if (receiver >= 0) {
        Rgb incident{0, 0, 0};
        for (Worker& x : workers)
          for (int c = 0; c < kChannels; ++c) incident[c] += x.ctx.incident[c];
        finish(incident);
      }
      for (;;) {
        while (next_receiver >= receivers.size()) {
          if (emitter >= 0) {
            core.ClearUnshot(emitter, core.root(emitter));
            state.list().Update(emitter, 0);
            emitter = -1;
          }
          if (state.Convergence() >= core.options().convergence ||
              shots >= core.options().max_shots) {
            done = true;
            return;
          }
          emitter = state.list().Top([](int) { return true; });
          if (emitter < 0) {
            done = true;
            return;
          }
          shot = shots++;
          core.Flush(emitter, core.root(emitter));  // its subtree is read as the emitter
          next_receiver = 0;
          core.ShotReceivers(emitter, core.root(emitter), shot, w.ctx, receivers);
          clock.Maybe(probe, state, shots);
        }
        receiver = receivers[next_receiver++];
        // Enough pairs for every worker to have several (load balance across unequal ones).
        pairs = core.ExpandTransfer(emitter, core.root(emitter), receiver, core.root(receiver),
                                    w.ctx, 4 * n);
        next_pair = 0;
        if (static_cast<int>(pairs.size()) >= 2 * n) return;  // worth sharing
        w.ctx.incident = {0, 0, 0};
        Element* copy = w.copy->For(emitter, shot, core.root(emitter), w.ctx, w.copies);
        for (const Solver::ElementPair& p : pairs) core.RefinePair(emitter, receiver, {p.receiver, copy}, w.ctx);
        finish(w.ctx.incident);
      }
    };

    RunWorkers(workers, counters, probe, [&](Worker& w) {
      for (;;) {
        if (w.id == 0) advance(w);
        const uint64_t t0 = ReadCycles();
        phase.arrive_and_wait();  // the transfer is ready (or the run is over)
        w.counters->idle_task_cycles += ReadCycles() - t0;
        if (done) return;
        w.ctx.incident = {0, 0, 0};
        Element* copy = w.copy->For(emitter, shot, core.root(emitter), w.ctx, w.copies);
        for (size_t i = next_pair++; i < pairs.size(); i = next_pair++)
          core.RefinePair(emitter, receiver, {pairs[i].receiver, copy}, w.ctx);
        const uint64_t t1 = ReadCycles();
        phase.arrive_and_wait();  // every pair of this transfer is done
        w.counters->idle_task_cycles += ReadCycles() - t1;
      }
    });
    VariantStats stats = FinishRun(state, workers, counters, arenas, shots, start);
    stats.scheduler.runtime_concurrency = n;
    return stats;
  }
};

HRAD_REGISTER_VARIANT(ElementLevel, "element");

}  // namespace
}  // namespace hrad
