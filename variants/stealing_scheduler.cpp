// The stealing scheduler, as SPLASH-2's radiosity: every worker has its own deque of
// transfers. A worker that finds fewer transfers queued than there are workers chooses the
// next emitter (the paper's policy) and pushes that shot's transfers onto its own deque; it
// takes them from the bottom, in the policy's order, and idle workers steal from the top of
// the others' deques. Locks: `emitter_selection` (choosing emitters, finishing them, waiting
// for work) and `task_deque` (one per worker).
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>

#include "variants/registry.h"
#include "variants/run_common.h"
#include "variants/task_manager.h"
#include "variants/worker_pool.h"

namespace hrad {
namespace {

class StealingTasks {
 public:
  StealingTasks(SharedState& state, Scheduler& policy, int workers)
      : state_(state),
        policy_(policy),
        n_(workers),
        deques_(new Deque[workers]),
        remaining_(state.core().patch_count()),
        incoming_(state.core().patch_count()) {}

  // As TaskManager::Next: the next transfer for this worker, false once the run is over.
  bool Next(Worker& w, Task* task) {
    for (;;) {
      const uint64_t seen = version_.load();
      // Refill, as the paper's task manager does, unless another worker is choosing now.
      if (!stopping_.load() && queued_.load() < n_) {
        std::unique_lock<InstrumentedMutex> lock(select_lock_, std::try_to_lock);
        if (lock.owns_lock() && !stopping_.load()) SelectEmitterLocked(w, lock);
      }
      if (Pop(w, task) || Steal(w, task)) return true;
      std::unique_lock<InstrumentedMutex> lock(select_lock_);
      if (!stopping_.load() && queued_.load() < n_ && SelectEmitterLocked(w, lock)) continue;
      if (version_.load() != seen) continue;  // transfers pushed or released since we looked
      if (queued_.load() == 0 && in_flight_.load() == 0) {
        // Nothing queued or running: merge the lures still pending (as the task manager).
        const SolveOptions& o = state_.core().options();
        if (state_.MergeRemaining(w) &&
            !(state_.Convergence() >= o.convergence || shots_.load() >= o.max_shots)) {
          stopping_ = false;
          continue;
        }
        stopping_ = true;
        ++version_;
        wake_.notify_all();
        return false;
      }
      WaitForWork(wake_, lock, *w.counters);
    }
  }

  void Done(Worker& w, const Task& task) {
    const bool released = incoming_[task.receiver].fetch_sub(1) == 1 && !state_.options().lures;
    if (remaining_[task.emitter].fetch_sub(1) == 1) {
      // Still in flight until finished (see TaskManager::Done).
      state_.FinishEmitter(task.emitter, w);
      {
        std::lock_guard<InstrumentedMutex> lock(select_lock_);
        shooting_.erase(std::find(shooting_.begin(), shooting_.end(), task.emitter));
        in_flight_.fetch_sub(1);
        ++version_;
      }
      wake_.notify_all();
      return;
    }
    // Waiters care when the last transfer in flight ends (the run may be over) and, without
    // lures, when a surface is owed nothing more (it may be chosen).
    if (in_flight_.fetch_sub(1) == 1 || released) {
      {
        std::lock_guard<InstrumentedMutex> lock(select_lock_);
        ++version_;
      }
      wake_.notify_all();
    }
  }

  int64_t shots() const { return shots_.load(std::memory_order_relaxed); }

 private:
  struct alignas(64) Deque {
    InstrumentedMutex lock{LockClass::kTaskDeque};
    std::deque<Task> tasks;       // front: the top (stolen first); back: the bottom
    std::atomic<int> size{0};     // a hint read without the lock
  };

  // Without lures, a transfer into a surface being shot waits in its deque.
  bool Runnable(const Task& t) const { return state_.options().lures || !state_.shooting(t.receiver); }

  // Under the deque's lock. In flight before it leaves the queue: whoever sees neither
  // counts finds the run truly idle (see Next).
  void Take(Deque& d, std::deque<Task>::iterator it, Task* task) {
    *task = *it;
    in_flight_.fetch_add(1);
    d.tasks.erase(it);
    d.size.store(static_cast<int>(d.tasks.size()));
    queued_.fetch_sub(1);
  }

  bool Pop(Worker& w, Task* task) {
    Deque& d = deques_[w.id];
    if (d.size.load(std::memory_order_relaxed) == 0) return false;
    std::lock_guard<InstrumentedMutex> lock(d.lock);
    for (auto it = d.tasks.end(); it != d.tasks.begin();) {
      --it;
      if (Runnable(*it)) return Take(d, it, task), true;
    }
    return false;
  }

  bool Steal(Worker& w, Task* task) {
    for (int k = 1; k < n_; ++k) {
      Deque& d = deques_[(w.id + k) % n_];
      if (d.size.load(std::memory_order_relaxed) == 0) continue;
      std::lock_guard<InstrumentedMutex> lock(d.lock);
      for (auto it = d.tasks.begin(); it != d.tasks.end(); ++it)
        if (Runnable(*it)) {
          Take(d, it, task);
          ++w.counters->steals;
          return true;
        }
    }
    return false;
  }

  // As TaskManager::SelectEmitterLocked, pushing the shot onto this worker's deque.
  bool SelectEmitterLocked(Worker& w, std::unique_lock<InstrumentedMutex>& lock) {
    Solver& core = state_.core();
    if (state_.Convergence() >= core.options().convergence ||
        shots_.load() >= core.options().max_shots) {
      stopping_ = true;
      return false;
    }
    const bool lures = state_.options().lures;
    const Scheduler::Eligible eligible = [&](int id) {
      return !state_.shooting(id) && (lures || incoming_[id].load() == 0);
    };
    const int e = policy_.PickEmitter(state_, eligible, shooting_);
    if (e < 0) return false;
    shooting_.push_back(e);
    state_.BeginEmitter(e);
    const int64_t shot = shots_++;
    state_.SetNextHint(policy_.LikelyNextEmitter(state_, eligible));
    in_flight_.fetch_add(1);
    if (lures) lock.unlock();
    core.ShotReceivers(e, core.root(e), shot, w.ctx, w.receivers);
    policy_.OrderReceivers(core, e, w.receivers);
    if (lures) lock.lock();
    remaining_[e].store(static_cast<int>(w.receivers.size()));
    for (int r : w.receivers) incoming_[r].fetch_add(1);
    {
      // The bottom gets the policy's first receiver, which the owner takes first.
      Deque& d = deques_[w.id];
      std::lock_guard<InstrumentedMutex> dl(d.lock);
      for (auto it = w.receivers.rbegin(); it != w.receivers.rend(); ++it) d.tasks.push_back({e, *it, shot});
      d.size.store(static_cast<int>(d.tasks.size()));
      queued_.fetch_add(static_cast<int>(w.receivers.size()));
    }
    in_flight_.fetch_sub(1);
    if (w.receivers.empty()) {
      lock.unlock();
      state_.FinishEmitter(e, w);
      lock.lock();
      shooting_.erase(std::find(shooting_.begin(), shooting_.end(), e));
    }
    ++version_;
    wake_.notify_all();
    return true;
  }

  SharedState& state_;
  Scheduler& policy_;
  const int n_;
  std::unique_ptr<Deque[]> deques_;
  InstrumentedMutex select_lock_{LockClass::kEmitterSelection};
  std::condition_variable_any wake_;
  std::vector<std::atomic<int>> remaining_;  // per emitter: its transfers not yet done
  std::vector<std::atomic<int>> incoming_;   // per receiver: transfers queued or in flight
  std::vector<int> shooting_;                // under select_lock_
  std::atomic<int> queued_{0};               // in the deques
  std::atomic<int> in_flight_{0};            // taken and not done, or being chosen
  std::atomic<uint64_t> version_{0};         // bumped under select_lock_ when waiters may go on
  std::atomic<int64_t> shots_{0};
  std::atomic<bool> stopping_{false};
};

class StealingScheduler final : public Scheduler {
 public:
  std::string_view Name() const override { return "stealing"; }
  bool Schedules(std::string_view variant) const override { return variant == "transfer"; }
  int64_t RunTransfers(TransferRun& run) override {
    StealingTasks tasks(run.state, *this, static_cast<int>(run.workers.size()));
    return DrainTasks(run, tasks);
  }
};

HRAD_REGISTER_SCHEDULER(StealingScheduler, "stealing");

}  // namespace
}  // namespace hrad
