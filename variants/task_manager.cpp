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

bool TaskManager::Batches() const {
  return state_.options().task_batches && state_.options().lures;
}

bool TaskManager::Next(Worker& w, std::vector<Task>* batch, double visit_cycles) {
  std::unique_lock<InstrumentedMutex> lock(lock_);
  batch->clear();
  for (;;) {
    if (Batches() && !queue_.empty()) {
      const int n = TaskBatchSize(queue_.size(), refill_, visit_cycles, transfer_cycles_,
                                  state_.options().task_batch_grain);
      batch->assign(queue_.begin(), queue_.begin() + n);
      queue_.erase(queue_.begin(), queue_.begin() + n);
      in_flight_ += n;
      return true;
    }
    // Without lures, a transfer into a surface being shot waits in the queue.
    for (auto it = queue_.begin(); it != queue_.end(); ++it)
      if (state_.options().lures || !state_.shooting(it->receiver)) {
        batch->push_back(*it);
        queue_.erase(it);
        ++in_flight_;
        return true;
      }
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

void TaskManager::Done(Worker& w, const std::vector<Task>& batch, uint64_t cycles) {
  std::vector<int> finished;  // emitters whose last transfer this was (rare: once a shot)
  {
    std::lock_guard<InstrumentedMutex> lock(lock_);
    for (const Task& task : batch) {
      --incoming_[task.receiver];
      // The last one stays in flight until its emitter is finished: an idle worker must not
      // conclude that nothing is going on while its unshot power is about to change.
      if (--remaining_[task.emitter] == 0)
        finished.push_back(task.emitter);
      else
        --in_flight_;
    }
    if (Batches() && !batch.empty()) {
      const double mean = static_cast<double>(cycles) / static_cast<double>(batch.size());
      transfer_cycles_ = MovingCost(transfer_cycles_, mean);
    }
  }
  for (const int e : finished) {  // outside the lock, one at a time
    state_.FinishEmitter(e, w);
    std::lock_guard<InstrumentedMutex> lock(lock_);
    --in_flight_;
    shooting_.erase(std::find(shooting_.begin(), shooting_.end(), e));
  }
  wake_.notify_all();
}

int64_t RunTaskManager(TransferRun& run, Scheduler& policy) {
  TaskManager tasks(run.state, policy, static_cast<int>(run.workers.size()));
  RunWorkers(run.workers, run.counters, run.probe, [&](Worker& w) {
    std::vector<Task> batch;
    double visit = 0;  // this worker's cycles per visit outside its transfers (moving average)
    // A visit's own cost: its cycles less its idle waits and the shot work done in it
    // (culling, copies, lure merges, push/pull), which batches do not save. A transfer's
    // cost: all of RunTransfer (its receiver's push/pull too).
    const auto shot_work = [&] {
      const auto& c = w.counters->phase_cycles;
      return w.counters->idle_task_cycles + c[static_cast<int>(Phase::kReceivers)] +
             c[static_cast<int>(Phase::kCopy)] + c[static_cast<int>(Phase::kLureMerge)] +
             c[static_cast<int>(Phase::kPushPull)];
    };
    for (;;) {
      const uint64_t work0 = shot_work(), t0 = ReadCycles();
      if (!tasks.Next(w, &batch, visit)) break;
      const uint64_t t1 = ReadCycles(), work1 = shot_work();
      for (const Task& t : batch) RunTransfer(run.state, w, t);
      const uint64_t t2 = ReadCycles(), work2 = shot_work();
      tasks.Done(w, batch, t2 - t1);
      const uint64_t t3 = ReadCycles(), work3 = shot_work();
      const uint64_t own = (t1 - t0) + (t3 - t2), other = (work1 - work0) + (work3 - work2);
      const double cost = own > other ? static_cast<double>(own - other) : 0.0;
      visit = MovingCost(visit, cost);
      run.clock.Maybe(run.probe, run.state, tasks.shots());
    }
  });
  run.stats.runtime_concurrency = static_cast<int>(run.workers.size());
  return tasks.shots();
}

}  // namespace hrad
