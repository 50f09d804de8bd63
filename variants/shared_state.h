// What the parallel variants share: one lock per receiving surface, the emitter lock (a
// surface being shot is read by lazy copies and must not change until its last transfer),
// pending lures, the sorted list of surfaces by unshot power (naive or optimized), and the
// receive protocol that ties them together.
#pragma once

#include <atomic>
#include <memory>
#include <set>
#include <vector>

#include "solver/solver.h"
#include "solver/sync.h"
#include "variants/lazy_copy.h"
#include "variants/lure.h"
#include "variants/variant.h"

namespace hrad {

// One worker thread's state.
struct Worker {
  int id = 0;
  TransferContext ctx;
  std::unique_ptr<EmitterCopy> copy;
  WorkerCounters* counters = nullptr;
  LureStats lures;
  CopyStats copies;
  std::vector<int> receivers;  // scratch: one shot's receivers
};

// The paper's sorted list. `naive` (its first version): every receiver update removes and
// re-inserts the surface in an ordered set under one lock. `optimized`: a receiver stores its
// key in its own slot without any lock; the emitter is chosen by a scan of the slots when
// one is needed. The optimized list's total is its keys' sum at the last Resum plus what
// each writer changed since, on a cache line of the writer's own (one shared total, updated
// after every transfer by every worker, moved its line between the cores each time).
// Optimized, an update is two plain stores and no locked instruction: a surface's key has
// one writer at a time (its receiver lock's holder, or at element level the worker that
// finishes it in that shot), and each writer its own slot.
class SharedSortedList {
 public:
  // `writers`: the workers that update it, numbered from 0.
  SharedSortedList(int size, QueueKind kind, int writers);
  void Update(int id, double key, int writer);
  double Key(int id) const { return keys_[id].load(std::memory_order_relaxed); }
  // The surface with the largest key among those `eligible` says yes to, or -1.
  template <typename Eligible>
  int Top(Eligible&& eligible);
  double Total() const;
  // Sums the keys again (with no Update running).
  void Resum();

 private:
  struct alignas(64) Delta {
    std::atomic<double> sum{0};
  };
  QueueKind kind_;
  std::vector<std::atomic<double>> keys_;
  std::atomic<double> total_{0};  // naive: the total; optimized: the sum at the last Resum
  int writers_;
  std::unique_ptr<Delta[]> deltas_;  // optimized: changes since, by writer
  InstrumentedMutex lock_{LockClass::kSortedList};
  std::set<std::pair<double, int>> ordered_;  // naive only: (-key, id), under lock_
};

class SharedState {
 public:
  SharedState(Solver& core, const VariantOptions& options);

  Solver& core() { return core_; }
  const VariantOptions& options() const { return options_; }
  SharedSortedList& list() { return list_; }
  double initial_unshot() const { return initial_unshot_; }
  // 1 - unshot / initial unshot, counting the power waiting in pending lures, which no
  // surface's key shows yet (stopping without it would stop early).
  double Convergence() const;

  bool shooting(int patch) const { return surfaces_[patch].shooting.load(std::memory_order_acquire); }
  // The emitter lock: from its selection until its last transfer, a surface does not change.
  // Takes what it owes from its light first (Solver::RepayDebt).
  void BeginEmitter(int emitter);
  // After its last transfer: zero its unshot radiosity, settle the shot's account
  // (Solver::SettleShot; the emitter owes any excess) and let it receive again.
  void FinishEmitter(int emitter, Worker& w);
  // A shot whose emitter finished before its last transfers (DetachCopy): its power,
  // counted as pending until EndDetached, what it shot, and what it has delivered so far
  // (the caller adds the rest: Receive's `delivered`).
  struct Detached {
    double power = 0;
    Rgb shot{0, 0, 0};
    Rgb delivered{0, 0, 0};
  };
  // Makes the worker's copy independent of the original (a deep copy), then finishes the
  // emitter early so others can deliver into it (emitter_level, lures off).
  Detached DetachCopy(int emitter, Worker& w);
  // After the detached shot's last transfer: settles its account.
  void EndDetached(int emitter, const Detached& shot);

  // Delivers one transfer from `emitter` (shot from `copy`) into `receiver`: directly under
  // its lock, or into a lure when the receiver is locked, being shot, or likely to be shot
  // next. With lures off this waits for the receiver's lock, and returns false without
  // transferring if the receiver is being shot (the caller delivers later). What arrived
  // is added to `delivered`, or, if null, to the emitter's current shot (FinishEmitter).
  bool Receive(int emitter, Element* copy, int receiver, Worker& w, Rgb* delivered = nullptr);
  // The surface the scheduler expects to shoot next (lure heuristic); -1 if none.
  void SetNextHint(int patch) { next_hint_.store(patch, std::memory_order_relaxed); }

  // Merges every lure still pending, when no transfer is running; true if there were any.
  bool MergeRemaining(Worker& w);

 private:
  struct Surface {
    InstrumentedSpinLock lock{LockClass::kReceiver};
    std::atomic<bool> shooting{false};
    InstrumentedSpinLock pending_lock{LockClass::kPendingLures};
    std::vector<Lure> pending;  // under pending_lock
    std::vector<double> pending_powers;  // LurePower of each, under pending_lock
    std::atomic<int> pending_count{0};
    std::atomic<double> delivered[kChannels] = {0, 0, 0};  // by its current shot
  };
  // FinishEmitter's work; settles the shot's account unless `detached` is given, which gets
  // what it shot and what it delivered so far instead.
  void Finish(int emitter, Worker& w, Detached* detached);
  // With the receiver's lock held: merge pending lures, push/pull, update its key, unlock;
  // again if lures arrived meanwhile and the lock is free.
  void ReleaseReceiver(int receiver, Worker& w);
  void TryDrain(int receiver, Worker& w);

  Solver& core_;
  VariantOptions options_;
  std::unique_ptr<Surface[]> surfaces_;
  SharedSortedList list_;
  double initial_unshot_ = 0;
  std::atomic<int> next_hint_{-1};
  std::atomic<double> pending_power_{0};
};

template <typename Eligible>
int SharedSortedList::Top(Eligible&& eligible) {
  if (kind_ == QueueKind::kNaive) {
    std::lock_guard<InstrumentedMutex> lock(lock_);
    for (const auto& [neg_key, id] : ordered_) {
      if (-neg_key <= 0) break;
      if (eligible(id)) return id;
    }
    return -1;
  }
  int best = -1;
  double best_key = 0;
  for (int i = 0; i < static_cast<int>(keys_.size()); ++i) {
    const double k = keys_[i].load(std::memory_order_relaxed);
    if (k > best_key && eligible(i)) best = i, best_key = k;
  }
  return best;
}

}  // namespace hrad
