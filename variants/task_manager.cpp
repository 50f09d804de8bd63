// The shared task manager.
#include "variants/task_manager.h"

#include <algorithm>
#include <mutex>

#include "variants/run_common.h"
#include "variants/worker_pool.h"

namespace hrad {

TaskManager::TaskManager(SharedState& state, Scheduler& policy, int workers)
    : state_(state),
      policy_(policy),
      remaining_(state.core().patch_count(), 0),
      incoming_(state.core().patch_count(), 0),
      refill_(workers) {}

bool TaskManager::SelectEmitterLocked(Worker& w, std::unique_lock<InstrumentedMutex>& lock) {
  Solver& core = state_.core();
  if (state_.Convergence() >= core.options().convergence ||
      shots_.load() >= core.options().max_shots) {
    stopping_ = true;
    return false;
  }
  // Without lures a surface still owed transfers cannot be shot: its emitter lock would
  // make those transfers wait on it while its own wait on theirs (a deadlock).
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
  // The receivers (culling casts thousands of rays) are found outside the lock, while the
  // shot counts as in flight; without lures the lock stays held, since a surface must not
  // be chosen before the transfers owed to it are queued (see eligible).
  ++in_flight_;
  if (lures) lock.unlock();
  core.ShotReceivers(e, core.root(e), shot, w.ctx, w.receivers);
  policy_.OrderReceivers(core, e, w.receivers);
  if (lures) lock.lock();
  for (int r : w.receivers) {
    queue_.push_back({e, r, shot});
    ++incoming_[r];
  }
  remaining_[e] = static_cast<int>(w.receivers.size());
  --in_flight_;
  if (w.receivers.empty()) {
    lock.unlock();
    state_.FinishEmitter(e, w);
    lock.lock();
    shooting_.erase(std::find(shooting_.begin(), shooting_.end(), e));
  }
  wake_.notify_all();
  return true;
}

bool TaskManager::Next(Worker& w, Task* task) {
  std::unique_lock<InstrumentedMutex> lock(lock_);
  auto take = [&](std::deque<Task>::iterator it) {
    *task = *it;
    queue_.erase(it);
    ++in_flight_;
    return true;
  };
  for (;;) {
    // Without lures, a transfer into a surface being shot waits in the queue.
    for (auto it = queue_.begin(); it != queue_.end(); ++it)
      if (state_.options().lures || !state_.shooting(it->receiver)) return take(it);
    if (!stopping_ && static_cast<int>(queue_.size()) < refill_ && SelectEmitterLocked(w, lock))
      continue;
    if (queue_.empty() && in_flight_ == 0) {
      // Nobody else is working: lures still pending hold unshot power the sorted list does
      // not know of yet. Merge them; if that puts the run back below its target, go on.
      if (state_.MergeRemaining(w) && !(state_.Convergence() >= state_.core().options().convergence ||
                                        shots_.load() >= state_.core().options().max_shots)) {
        stopping_ = false;
        continue;
      }
      // Converged, out of budget, or no surface left with unshot power.
      stopping_ = true;
      wake_.notify_all();
      return false;
    }
    WaitForWork(wake_, lock, *w.counters);
  }
}

void TaskManager::Done(Worker& w, const Task& task) {
  bool last = false;
  {
    std::lock_guard<InstrumentedMutex> lock(lock_);
    --incoming_[task.receiver];
    last = --remaining_[task.emitter] == 0;
    if (!last) --in_flight_;
  }
  if (last) {
    // Still in flight until the emitter is finished: an idle worker must not conclude
    // that nothing is going on while its unshot power is about to change.
    state_.FinishEmitter(task.emitter, w);
    std::lock_guard<InstrumentedMutex> lock(lock_);
    --in_flight_;
    shooting_.erase(std::find(shooting_.begin(), shooting_.end(), task.emitter));
  }
  wake_.notify_all();
}

int64_t RunTaskManager(TransferRun& run, Scheduler& policy) {
  TaskManager tasks(run.state, policy, static_cast<int>(run.workers.size()));
  return DrainTasks(run, tasks);
}

}  // namespace hrad
