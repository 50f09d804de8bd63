// The tbb scheduler: oneTBB's work-stealing task scheduler, the production baseline. Every
// transfer is a task of one task_group in a task_arena of --threads slots; a worker runs
// the transfers in its slot's worker state. After each transfer, whoever ran it chooses
// emitters (the paper's policy) while fewer transfers wait than there are slots, and spawns
// their transfers: no barrier between shots, and oneTBB alone decides who runs what.
// Lock: `emitter_selection` (choosing and finishing emitters). Idle time is what a slot's
// thread did not spend in transfers between the run's start and its last transfer; the
// result's `scheduler.runtime_concurrency` is oneTBB's own count of the arena's threads.
#include <tbb/global_control.h>
#include <tbb/task_scheduler_observer.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <mutex>

#include "variants/registry.h"
#include "variants/run_common.h"

namespace hrad {
namespace {

class TbbRun {
 public:
  TbbRun(TransferRun& run, Scheduler& policy)
      : run_(run),
        state_(run.state),
        policy_(policy),
        n_(static_cast<int>(run.workers.size())),
        remaining_(state_.core().patch_count(), 0),
        incoming_(state_.core().patch_count(), 0),
        deferred_(state_.core().patch_count()),
        slots_(n_) {}

  int64_t Run() {
    run_.counters.assign(run_.workers.size(), WorkerCounters{});
    for (size_t i = 0; i < run_.workers.size(); ++i) run_.workers[i].counters = &run_.counters[i];
    // oneTBB allows one thread per core unless told more (the variants test oversubscribes).
    // Embree's device must not cap it either (solver/visibility.cpp).
    tbb::global_control allow(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(n_));
    tbb::task_arena arena(n_);
    start_ = ReadCycles();
    Observer observer(arena, *this);
    arena.execute([&] {
      run_.stats.runtime_concurrency = tbb::this_task_arena::max_concurrency();
      for (;;) {
        Worker& w = Enter();
        const bool spawned = Refill(w);
        Leave(w);
        if (spawned) {
          group_.wait();
          continue;
        }
        // Nothing spawned and nothing running: merge pending lures (as the task manager);
        // go on if that puts the run back below its target.
        Enter();
        const bool more = state_.MergeRemaining(w) && !Over();
        Leave(w);
        if (!more) break;
        stopping_ = false;
      }
    });
    observer.observe(false);
    uint64_t last = start_;  // the last worker's stop: what follows is wrap-up
    for (const Slot& s : slots_) last = std::max(last, s.last_end);
    for (int i = 0; i < n_; ++i) {
      WorkerCounters& c = run_.counters[i];
      const Slot& s = slots_[i];
      c.start_cycles = start_;
      c.stop_cycles = s.last_end ? s.last_end : start_;
      c.busy_cycles = s.busy;
      c.idle_barrier_cycles = last - c.stop_cycles;
      const uint64_t span = c.stop_cycles - c.start_cycles;
      c.idle_task_cycles = span > s.busy ? span - s.busy : 0;
      run_.workers[i].copy->Reset();
    }
    run_.stats.deferred = deferred_count_;
    return shots_.load();
  }

 private:
  // The harness's start and stop hooks (pinning, counters) as threads enter and leave the
  // arena. A thread that leaves and comes back starts a new stretch.
  class Observer final : public tbb::task_scheduler_observer {
   public:
    Observer(tbb::task_arena& arena, TbbRun& run) : tbb::task_scheduler_observer(arena), run_(run) {
      observe(true);
    }
    void on_scheduler_entry(bool) override {
      if (const int i = Index(); i >= 0) run_.run_.probe.OnWorkerStart(i);
    }
    void on_scheduler_exit(bool) override {
      if (const int i = Index(); i >= 0) run_.run_.probe.OnWorkerStop(i);
    }
    int Index() const {
      const int i = tbb::this_task_arena::current_thread_index();
      return i >= 0 && i < run_.n_ ? i : -1;
    }

   private:
    TbbRun& run_;
  };

  struct alignas(64) Slot {
    uint64_t busy = 0, last_end = 0;
  };

  // The worker of the calling thread's slot, its counters current until Leave.
  Worker& Enter() {
    Worker& w = run_.workers[tbb::this_task_arena::current_thread_index()];
    SetCurrentWorkerCounters(w.counters, w.id);
    entered_at_ = ReadCycles();  // thread-local below
    w.counters->StartClock(entered_at_);
    return w;
  }
  void Leave(Worker& w) {
    const uint64_t now = ReadCycles();
    w.counters->SwitchPhase(Phase::kScheduling, now);
    Slot& s = slots_[w.id];
    s.busy += now - entered_at_;
    s.last_end = now;
    SetCurrentWorkerCounters(nullptr);
  }

  bool Over() const {
    const SolveOptions& o = state_.core().options();
    return state_.Convergence() >= o.convergence || shots_.load() >= o.max_shots;
  }

  void Spawn(const Task& t) {
    queued_.fetch_add(1);
    group_.run([this, t] { Execute(t); });
  }

  void Execute(const Task& t) {
    queued_.fetch_sub(1);
    Worker& w = Enter();
    if (!state_.options().lures) {
      // Without lures, a transfer into a surface being shot waits until it is finished: the
      // surface cannot become an emitter while this transfer is owed to it.
      std::lock_guard<InstrumentedMutex> lock(select_lock_);
      if (state_.shooting(t.receiver)) {
        deferred_[t.receiver].push_back(t);
        ++deferred_count_;
        Leave(w);
        return;
      }
    }
    RunTransfer(state_, w, t);
    Done(w, t);
    Refill(w);
    run_.clock.Maybe(run_.probe, state_, shots_.load());
    Leave(w);
  }

  void Done(Worker& w, const Task& t) {
    std::unique_lock<InstrumentedMutex> lock(select_lock_);
    --incoming_[t.receiver];
    if (--remaining_[t.emitter] > 0) return;
    lock.unlock();
    state_.FinishEmitter(t.emitter, w);
    lock.lock();
    shooting_.erase(std::find(shooting_.begin(), shooting_.end(), t.emitter));
    std::vector<Task> held;
    held.swap(deferred_[t.emitter]);
    for (const Task& d : held) Spawn(d);
  }

  // Chooses emitters while fewer transfers wait than there are slots; true if it spawned.
  bool Refill(Worker& w) {
    if (stopping_.load() || queued_.load() >= n_) return false;
    std::unique_lock<InstrumentedMutex> lock(select_lock_);
    bool any = false;
    while (!stopping_.load() && queued_.load() < n_ && SelectEmitterLocked(w, lock)) any = true;
    return any;
  }

  // As TaskManager::SelectEmitterLocked, spawning the shot's transfers.
  bool SelectEmitterLocked(Worker& w, std::unique_lock<InstrumentedMutex>& lock) {
    Solver& core = state_.core();
    if (Over()) {
      stopping_ = true;
      return false;
    }
    const bool lures = state_.options().lures;
    const Scheduler::Eligible eligible = [&](int id) {
      return !state_.shooting(id) && (lures || incoming_[id] == 0);
    };
    const int e = policy_.PickEmitter(state_, eligible, shooting_);
    if (e < 0) return false;
    shooting_.push_back(e);
    state_.BeginEmitter(e);
    const int64_t shot = shots_++;
    state_.SetNextHint(policy_.LikelyNextEmitter(state_, eligible));
    std::vector<int> receivers;  // the worker's scratch may be in use further up its stack
    if (lures) lock.unlock();
    core.ShotReceivers(e, core.root(e), shot, w.ctx, receivers);
    policy_.OrderReceivers(core, e, receivers);
    if (lures) lock.lock();
    remaining_[e] = static_cast<int>(receivers.size());
    for (int r : receivers) ++incoming_[r];
    for (int r : receivers) Spawn({e, r, shot});
    if (receivers.empty()) {
      lock.unlock();
      state_.FinishEmitter(e, w);
      lock.lock();
      shooting_.erase(std::find(shooting_.begin(), shooting_.end(), e));
      std::vector<Task> held;
      held.swap(deferred_[e]);
      for (const Task& d : held) Spawn(d);
    }
    return true;
  }

  TransferRun& run_;
  SharedState& state_;
  Scheduler& policy_;
  const int n_;
  tbb::task_group group_;
  InstrumentedMutex select_lock_{LockClass::kEmitterSelection};
  // Under select_lock_:
  std::vector<int> remaining_;  // per emitter: its transfers not yet done
  std::vector<int> incoming_;   // per receiver: transfers spawned and not done
  std::vector<int> shooting_;
  std::vector<std::vector<Task>> deferred_;  // per surface being shot: transfers into it
  int64_t deferred_count_ = 0;
  std::atomic<int> queued_{0};  // spawned, not started
  std::atomic<int64_t> shots_{0};
  std::atomic<bool> stopping_{false};
  std::vector<Slot> slots_;  // each written by its slot's thread only
  uint64_t start_ = 0;
  static thread_local uint64_t entered_at_;
};

thread_local uint64_t TbbRun::entered_at_ = 0;

class TbbScheduler final : public Scheduler {
 public:
  std::string_view Name() const override { return "tbb"; }
  bool Schedules(std::string_view variant) const override { return variant == "transfer"; }
  int64_t RunTransfers(TransferRun& run) override { return TbbRun(run, *this).Run(); }
};

HRAD_REGISTER_SCHEDULER(TbbScheduler, "tbb");

}  // namespace
}  // namespace hrad
