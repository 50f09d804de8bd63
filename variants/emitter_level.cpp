// Emitter-level parallelism (the paper's section 3.2, first granularity): each worker shoots
// a whole emitting surface, all its transfers, then takes the next one. The scheduler's
// policy picks the emitters and orders each one's receivers.
#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "variants/registry.h"
#include "variants/run_common.h"
#include "variants/scheduler.h"

namespace hrad {
namespace {

class EmitterLevel final : public Variant {
 public:
  std::string_view Name() const override { return "emitter"; }
  VariantStats Solve(Solver& core, const VariantOptions& options, Probe& probe) override {
    const std::unique_ptr<Scheduler> scheduler = MakeScheduler(options, Name());
    const RunStart start;
    InitializeCore(core);
    SharedState state(core, options);
    Arenas arenas = Arenas::Make(options.arena, options.threads);
    std::vector<Worker> workers = MakeWorkers(core, options, arenas.per_worker);
    std::vector<WorkerCounters> counters;
    ProgressClock clock(start.time);

    InstrumentedMutex select_lock(LockClass::kTaskManager);
    std::condition_variable_any wake;
    std::atomic<int64_t> shots{0};  // written under select_lock, read for progress without it
    int active = 0;
    std::vector<int> shooting;  // emitters being shot
    bool stopping = false;
    const Scheduler::Eligible eligible = [&](int id) { return !state.shooting(id); };

    RunWorkers(workers, counters, probe, [&](Worker& w) {
      for (;;) {
        int e = -1;
        int64_t shot = 0;
        {
          std::unique_lock<InstrumentedMutex> lock(select_lock);
          for (;;) {
            if (!stopping && (state.Convergence() >= core.options().convergence ||
                              shots >= core.options().max_shots))
              stopping = true;
            if (!stopping) {
              e = scheduler->PickEmitter(state, eligible, shooting);
              if (e >= 0) break;
            }
            if (active == 0) {
              // Nobody else is shooting: merge pending lures, whose power the list does not
              // know yet; go on if that puts the run back below its target.
              if (state.MergeRemaining(w) && !(state.Convergence() >= core.options().convergence ||
                                               shots >= core.options().max_shots)) {
                stopping = false;
                continue;
              }
              stopping = true;
              wake.notify_all();
              break;
            }
            if (stopping) break;
            WaitForWork(wake, lock, *w.counters);
          }
          if (e < 0) return;
          state.BeginEmitter(e);
          shooting.push_back(e);
          shot = shots++;
          ++active;
          state.SetNextHint(scheduler->LikelyNextEmitter(state, eligible));
        }
        ++w.counters->tasks;
        Shoot(state, *scheduler, e, shot, w);
        {
          std::lock_guard<InstrumentedMutex> lock(select_lock);
          --active;
          shooting.erase(std::find(shooting.begin(), shooting.end(), e));
        }
        wake.notify_all();
        clock.Maybe(probe, state, shots);
      }
    });
    VariantStats stats = FinishRun(state, workers, counters, arenas, shots.load(), start);
    stats.scheduler.runtime_concurrency = options.threads;
    return stats;
  }

 private:
  // All transfers of one emitter. Without lures, a receiver being shot by another worker is
  // deferred; if some are, this worker makes its copy independent and releases its own
  // emitter first, so two workers never wait on each other's emitter.
  static void Shoot(SharedState& state, Scheduler& scheduler, int e, int64_t shot, Worker& w) {
    Solver& core = state.core();
    Element* copy = w.copy->For(e, shot, core.root(e), w.ctx, w.copies);
    std::vector<int> deferred, receivers;
    core.ShotReceivers(e, core.root(e), shot, w.ctx, receivers);
    scheduler.OrderReceivers(core, e, receivers);
    for (int r : receivers)
      if (!state.Receive(e, copy, r, w)) deferred.push_back(r);
    if (deferred.empty()) {
      state.FinishEmitter(e, w);
      return;
    }
    SharedState::Detached detached = state.DetachCopy(e, w);
    copy = w.copy->root();
    while (!deferred.empty()) {
      std::vector<int> again;
      for (int r : deferred)
        if (!state.Receive(e, copy, r, w, &detached.delivered)) again.push_back(r);
      if (!again.empty()) {  // waiting for another worker's emitter: idle
        const uint64_t t0 = ReadCycles();
        std::this_thread::yield();
        w.counters->AddIdle(t0, ReadCycles());
      }
      deferred.swap(again);
    }
    state.EndDetached(e, detached);
  }
};

HRAD_REGISTER_VARIANT(EmitterLevel, "emitter");

}  // namespace
}  // namespace hrad
