// The paper's task manager (Algorithm 2): a shared queue of (emitter, receiver) transfers in
// nearly sequential order. When fewer tasks are queued than there are workers, the
// scheduler's policy chooses the next emitter and all its transfers are queued, in the
// policy's order: no barrier between shooting iterations.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <vector>

#include "variants/run_common.h"
#include "variants/scheduler.h"
#include "variants/shared_state.h"

namespace hrad {

class TaskManager {
 public:
  TaskManager(SharedState& state, Scheduler& policy, int workers);

  // The next task for this worker; false once the run is over (converged, or the shot
  // budget is spent, and nothing is left in flight). Waiting counts as idle cycles.
  bool Next(Worker& w, Task* task);
  // After a task's transfer: the emitter's last one finishes the emitter.
  void Done(Worker& w, const Task& task);
  int64_t shots() const { return shots_.load(std::memory_order_relaxed); }

 private:
  bool SelectEmitterLocked(Worker& w, std::unique_lock<InstrumentedMutex>& lock);

  SharedState& state_;
  Scheduler& policy_;
  InstrumentedMutex lock_{LockClass::kTaskManager};
  std::condition_variable_any wake_;
  std::deque<Task> queue_;
  std::vector<int> remaining_;  // per emitter: its tasks not yet done
  std::vector<int> incoming_;   // per receiver: tasks queued or in flight into it
  std::vector<int> shooting_;   // emitters selected and not yet finished
  int in_flight_ = 0;
  int refill_;
  std::atomic<int64_t> shots_{0};  // written under lock_, read for progress without it
  bool stopping_ = false;
};

// The workers of a transfer-level run taking their tasks from `tasks` (Next, Done, shots:
// a TaskManager or a scheduler's own) until it has none; returns the shots.
template <class Tasks>
int64_t DrainTasks(TransferRun& run, Tasks& tasks) {
  RunWorkers(run.workers, run.counters, run.probe, [&](Worker& w) {
    Task t;
    while (tasks.Next(w, &t)) {
      RunTransfer(run.state, w, t);
      tasks.Done(w, t);
      run.clock.Maybe(run.probe, run.state, tasks.shots());
    }
  });
  run.stats.runtime_concurrency = static_cast<int>(run.workers.size());
  return tasks.shots();
}

// The workers of a transfer-level run taking their tasks from one task manager whose
// emitters and receiver order come from `policy`; returns the shots.
int64_t RunTaskManager(TransferRun& run, Scheduler& policy);

}  // namespace hrad
