// The paper's task manager (Algorithm 2): a shared queue of (emitter, receiver) transfers in
// nearly sequential order. When fewer tasks are queued than there are workers, the
// scheduler's policy chooses the next emitter and all its transfers are queued, in the
// policy's order: no barrier between shooting iterations.
//
// Batches (VariantOptions::task_batches, with lures): a worker takes a run of consecutive
// transfers per visit instead of one, as many as make its visit cost at most 1/kTaskBatchGrain of
// the work it takes (variants/task_batches.h), by measured cost: the mean cycles of the transfers
// done so far, and the worker's own cycles per visit outside its transfers (the sections, their
// lock waits, the loop). At most half a fair share of what is queued (guided self-scheduling), so
// the last transfers of a shot still spread over the workers. Off, or without lures: one transfer
// per visit, the paper's protocol.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <vector>

#include "variants/run_common.h"
#include "variants/scheduler.h"
#include "variants/shared_state.h"
#include "variants/task_batches.h"

namespace hrad {

class TaskManager {
 public:
  TaskManager(SharedState& state, Scheduler& policy, int workers);

  // The next tasks for this worker (one, or a batch); false once the run is over
  // (converged, or the shot budget is spent, and nothing is left in flight). Waiting counts
  // as idle cycles. `visit_cycles`: the worker's measured cost of one visit (0: unknown).
  bool Next(Worker& w, std::vector<Task>* batch, double visit_cycles);
  // After a batch's transfers, which took `cycles`: an emitter's last one finishes the
  // emitter.
  void Done(Worker& w, const std::vector<Task>& batch, uint64_t cycles);
  int64_t shots() const { return shots_.load(std::memory_order_relaxed); }

 private:
  bool SelectEmitterLocked(Worker& w, std::unique_lock<InstrumentedMutex>& lock);
  bool Batches() const;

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
  double transfer_cycles_ = 0;     // the transfers' mean cost so far (moving average, batches on)
  std::atomic<int64_t> shots_{0};  // written under lock_, read for progress without it
  bool stopping_ = false;
};

// The workers of a transfer-level run taking their tasks one at a time from `tasks` (Next,
// Done, shots: a scheduler's own, as the stealing scheduler's deques) until it has none;
// returns the shots.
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
// emitters and receiver order come from `policy` (in batches when the options say so);
// returns the shots.
int64_t RunTaskManager(TransferRun& run, Scheduler& policy);

}  // namespace hrad
