// The variants' protocols on the simulator: see simulate.h.
#include "bench/simulate.h"

#include <algorithm>
#include <deque>
#include <memory>
#include <numeric>

#include "variants/task_batches.h"

namespace hrad {
namespace {

constexpr uint32_t kProtocolLock = 0;  // the traced mutexes are numbered from 1
constexpr int kWork = 0;               // the condition idle workers wait on
constexpr LockClass kTm = LockClass::kTaskManager;

// No task for this worker, with the protocol lock held: the run is over (wake the others and
// leave), or wait for work and ask again (`next`).
void EndOrWait(SimEngine& e, int p, bool over, int next) {
  if (over) {
    e.NotifyAll(p, kWork);
    e.Release(p, kProtocolLock, kTm);
    return;
  }
  e.ReleaseAndWait(p, kProtocolLock, kTm, kWork);
  e.Acquire(p, kProtocolLock, kTm);
  e.Then(p, next);
}

// After a task, with the protocol lock held: wake the idle, leave the lock for the worker
// loop's own work, take it again and ask for the next task (`next`).
void BackToTheLock(SimEngine& e, int p, uint64_t tail, int next) {
  e.NotifyAll(p, kWork);
  e.Release(p, kProtocolLock, kTm);
  e.Compute(p, tail);
  e.Acquire(p, kProtocolLock, kTm);
  e.Then(p, next);
}

// The paper's task manager (variants/task_manager.cpp) with the trace's shot order; with the
// trace's batches, each visit takes TaskBatchSize transfers, from the simulated
// visits' cost and the transfers' (their traced cycles), each a moving average as the run's.
class TransferProtocol final : public SimProtocol {
 public:
  enum Tag { kNext, kPush, kDone, kErase };
  TransferProtocol(const SimWorkload& w, int procs)
      : w_(w), refill_(procs), remaining_(w.shots.size(), 0),
        shooting_(static_cast<size_t>(MaxPatch(w)) + 1, 0),
        incoming_(static_cast<size_t>(MaxPatch(w)) + 1, 0), procs_(procs) {}

  void Start(SimEngine& e, int p) override {
    e.Acquire(p, kProtocolLock, kTm);
    e.Then(p, kNext);
  }

  void Call(SimEngine& e, int p, int tag, int64_t arg) override {
    switch (tag) {
      case kNext:
        return Next(e, p);
      case kPush: {
        const SimShot& shot = w_.shots[arg];
        for (size_t i = 0; i < shot.transfers.size(); ++i) {
          queue_.push_back({static_cast<int>(arg), static_cast<int>(i)});
          ++incoming_[shot.transfers[i].receiver];
        }
        remaining_[arg] = static_cast<int>(shot.transfers.size());
        --in_flight_;
        procs_[p].since = e.now(p);  // the selection is shot work, not the visit's
        if (shot.transfers.empty()) {
          ++in_flight_;  // until it is finished
          Finish(e, p, static_cast<int>(arg));
        } else {
          e.NotifyAll(p, kWork);
          e.Then(p, kNext);
        }
        return;
      }
      case kDone: {
        Proc& me = procs_[p];
        uint64_t cycles = 0;
        for (const auto& [s, i] : me.batch) {
          const SimTransfer& t = w_.shots[s].transfers[i];
          cycles += ComputeCycles(t.body);
          --incoming_[t.receiver];
          if (--remaining_[s] == 0)
            me.finished.push_back(s);
          else
            --in_flight_;
        }
        if (w_.batches && !me.batch.empty()) {
          const double mean = static_cast<double>(cycles) / static_cast<double>(me.batch.size());
          transfer_cycles_ = MovingCost(transfer_cycles_, mean);
        }
        me.batch.clear();
        me.since = e.now(p);
        return FinishOrBack(e, p);
      }
      case kErase:
        --in_flight_;
        shooting_[w_.shots[arg].emitter] = 0;
        procs_[p].since = e.now(p);  // the finish is shot work, not the visit's
        return FinishOrBack(e, p);
    }
  }
  int64_t transfers() const { return transfers_; }
  // Shots whose selection had to wait for their surface (kept in the traced order).
  int64_t delayed() const { return delayed_; }

 private:
  struct Proc {
    std::vector<std::pair<int, int>> batch;  // (shot, transfer) taken in this visit
    std::deque<int> finished;                // shots whose last transfer it did, to finish
    uint64_t since = 0;                      // the end of its last batch (or shot work)
    double visit = 0;                        // its visits' cost outside transfers (average)
    bool waited = false;                     // idle since `since`: not a visit's cost
  };
  static int MaxPatch(const SimWorkload& w) {
    int m = std::max(0, w.patches - 1);
    for (const SimShot& s : w.shots) {
      m = std::max(m, s.emitter);
      for (const SimTransfer& t : s.transfers) m = std::max(m, t.receiver);
    }
    return m;
  }
  // With the lock held, after a batch or an erase: finish the next emitter whose last
  // transfer it did, or go back for more.
  void FinishOrBack(SimEngine& e, int p) {
    Proc& me = procs_[p];
    if (!me.finished.empty()) {
      const int s = me.finished.front();
      me.finished.pop_front();
      return Finish(e, p, s);
    }
    BackToTheLock(e, p, w_.tail_cycles, kNext);
  }
  // With the lock held: the emitter's last transfer is done; finish it outside the lock.
  void Finish(SimEngine& e, int p, int s) {
    e.Release(p, kProtocolLock, kTm);
    e.Ops(p, &w_.shots[s].finish);
    e.Acquire(p, kProtocolLock, kTm);
    e.Compute(p, w_.section_cycles);
    e.Then(p, kErase, s);
  }
  // With the lock held: run the batch, then back to the lock for Done.
  void Take(SimEngine& e, int p) {
    Proc& me = procs_[p];
    e.Compute(p, w_.section_cycles);
    e.Release(p, kProtocolLock, kTm);
    for (const auto& [s, i] : me.batch) e.Ops(p, &w_.shots[s].transfers[i].body, true);
    e.Acquire(p, kProtocolLock, kTm);
    e.Compute(p, w_.section_cycles);
    e.Then(p, kDone);
  }
  // With the lock held (TaskManager::Next).
  void Next(SimEngine& e, int p) {
    Proc& me = procs_[p];
    if (w_.batches && w_.lures && !queue_.empty()) {
      // The visit's cost as the run measures it: from the end of the last batch to this
      // one's taking, and the two sections (idle waits and shot work left out).
      if (!me.waited && me.since > 0) {
        const double cost = static_cast<double>(e.now(p) - me.since + 2 * w_.section_cycles);
        me.visit = MovingCost(me.visit, cost);
      }
      me.waited = false;
      const int n = TaskBatchSize(queue_.size(), refill_, me.visit, transfer_cycles_, w_.batch_grain);
      for (int k = 0; k < n; ++k) {
        me.batch.push_back(queue_.front());
        queue_.pop_front();
      }
      in_flight_ += n, transfers_ += n;
      return Take(e, p);
    }
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      const SimTransfer& t = w_.shots[it->first].transfers[it->second];
      if (!w_.lures && shooting_[t.receiver]) continue;
      me.batch.push_back(*it);
      queue_.erase(it);
      ++in_flight_, ++transfers_;
      return Take(e, p);
    }
    if (static_cast<int>(queue_.size()) < refill_ && next_ < w_.shots.size()) {
      const SimShot& shot = w_.shots[next_];
      // The traced order is kept: a surface still being shot (or, without lures, still
      // owed transfers) waits to be chosen again, where the run would have chosen another.
      if (!shooting_[shot.emitter] && (w_.lures || incoming_[shot.emitter] == 0)) {
        const int s = static_cast<int>(next_++);
        shooting_[shot.emitter] = 1;
        ++in_flight_;
        e.Ops(p, &shot.select);
        if (!shot.receivers.empty()) {
          e.Release(p, kProtocolLock, kTm);
          e.Ops(p, &shot.receivers);
          e.Acquire(p, kProtocolLock, kTm);
        }
        e.Then(p, kPush, s);
        return;
      }
      if (delayed_at_ != next_) delayed_at_ = next_, ++delayed_;
    }
    me.waited = true;
    EndOrWait(e, p, queue_.empty() && in_flight_ == 0 && next_ >= w_.shots.size(), kNext);
  }

  const SimWorkload& w_;
  int refill_;
  std::deque<std::pair<int, int>> queue_;  // (shot, transfer)
  std::vector<int> remaining_;
  std::vector<char> shooting_;
  std::vector<int> incoming_;
  std::vector<Proc> procs_;
  double transfer_cycles_ = 0;
  size_t next_ = 0;
  int in_flight_ = 0;
  int64_t transfers_ = 0;
  int64_t delayed_ = 0;
  size_t delayed_at_ = ~size_t{0};
};

// Emitter level (variants/emitter_level.cpp): the next shot under one lock, all of it alone.
class EmitterProtocol final : public SimProtocol {
 public:
  enum Tag { kNext, kEnd };
  explicit EmitterProtocol(const SimWorkload& w) : w_(w) {
    int m = w.patches;
    for (const SimShot& s : w.shots) m = std::max(m, s.emitter + 1);
    shooting_.assign(static_cast<size_t>(m), 0);
  }
  void Start(SimEngine& e, int p) override {
    e.Acquire(p, kProtocolLock, kTm);
    e.Then(p, kNext);
  }
  void Call(SimEngine& e, int p, int tag, int64_t arg) override {
    if (tag == kEnd) {
      --active_;
      shooting_[w_.shots[arg].emitter] = 0;
      return BackToTheLock(e, p, w_.tail_cycles, kNext);
    }
    if (next_ < w_.shots.size() && !shooting_[w_.shots[next_].emitter]) {
      const int s = static_cast<int>(next_++);
      const SimShot& shot = w_.shots[s];
      shooting_[shot.emitter] = 1;
      ++active_;
      e.Ops(p, &shot.select);
      e.Release(p, kProtocolLock, kTm);
      e.Ops(p, &shot.body, true);
      e.Acquire(p, kProtocolLock, kTm);
      e.Compute(p, w_.section_cycles);
      e.Then(p, kEnd, s);
      return;
    }
    if (next_ < w_.shots.size() && delayed_at_ != next_) delayed_at_ = next_, ++delayed_;
    EndOrWait(e, p, next_ >= w_.shots.size() && active_ == 0, kNext);
  }
  int64_t delayed() const { return delayed_; }

 private:
  const SimWorkload& w_;
  std::vector<char> shooting_;
  size_t next_ = 0;
  int active_ = 0;
  int64_t delayed_ = 0;
  size_t delayed_at_ = ~size_t{0};
};

// Element level (variants/element_level.cpp).
class ElementProtocol final : public SimProtocol {
 public:
  enum Tag { kShot, kPlan, kTake, kPieceDone };
  // `take_cycles`: what each take costs more on a shared machine (SimMachine).
  ElementProtocol(const SimWorkload& w, int procs, uint64_t take_cycles)
      : w_(w), procs_(procs), take_cycles_(procs > 1 ? take_cycles : 0) {
    int m = w.patches;
    for (const SimShot& s : w.shots)
      for (const SimTransfer& t : s.transfers) m = std::max(m, t.receiver + 1);
    last_cost_.assign(static_cast<size_t>(m), -1);
  }
  void Start(SimEngine& e, int p) override { e.Then(p, kShot, 0); }
  void Call(SimEngine& e, int p, int tag, int64_t arg) override {
    switch (tag) {
      case kShot: {
        const size_t s = static_cast<size_t>(arg);
        if (s >= w_.shots.size()) return;  // the run is over
        const SimShot& shot = w_.shots[s];
        if (p == 0) e.Ops(p, &shot.advance);
        e.Arrive(p, 0);
        e.Compute(p, procs_ > 1 ? (shot.culling_cycles + procs_ - 1) / procs_ : shot.culling_cycles);
        if (p == 0) {
          e.Ops(p, &shot.plan);
          e.Then(p, kPlan, arg);
        }
        e.Arrive(p, 1);
        e.Ops(p, &shot.body);
        e.Then(p, kTake, arg);
        return;
      }
      case kPlan:
        return Plan(static_cast<size_t>(arg));
      case kTake:
        return Take(e, p, static_cast<size_t>(arg));
      case kPieceDone: {
        Split& sp = splits_[static_cast<size_t>(arg)];
        if (--sp.left == 0) e.Ops(p, &sp.finish);
        e.Then(p, kTake, current_);
        return;
      }
    }
  }
  int64_t splits() const { return static_cast<int64_t>(split_count_); }
  int64_t transfers() const { return transfers_; }

 private:
  struct Split {
    int left = 0;
    SimOps finish;  // nothing: the pieces share the whole transfer's cost
  };
  void Plan(size_t s) {
    const SimShot& shot = w_.shots[s];
    current_ = static_cast<int64_t>(s);
    int64_t known = 0, sum = 0;
    for (const SimTransfer& t : shot.transfers)
      if (last_cost_[t.receiver] >= 0) ++known, sum += last_cost_[t.receiver];
    const int64_t fallback = known > 0 ? std::max<int64_t>(1, sum / known) : 1;
    order_.clear();
    for (size_t i = 0; i < shot.transfers.size(); ++i) {
      const int r = shot.transfers[i].receiver;
      order_.push_back({last_cost_[r] >= 0 ? std::max<int64_t>(1, last_cost_[r]) : fallback,
                        static_cast<int>(i)});
    }
    std::stable_sort(order_.begin(), order_.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    left_ = 0;
    for (const auto& o : order_) left_ += o.first;
    next_ = 0;
    pool_.clear();
    splits_.clear();
    for (const SimTransfer& t : shot.transfers)
      last_cost_[t.receiver] = static_cast<int64_t>(ComputeCycles(t.body));
  }
  void Take(SimEngine& e, int p, size_t s) {
    const SimShot& shot = w_.shots[s];
    if (!pool_.empty()) {  // split transfers first: they hold up the shot
      const auto [split, cycles] = pool_.back();
      pool_.pop_back();
      e.Compute(p, cycles);
      e.Then(p, kPieceDone, split);
      return;
    }
    if (next_ < order_.size()) {
      const auto [expected, i] = order_[next_++];
      const int64_t left = left_;
      left_ -= expected;
      const SimTransfer& t = shot.transfers[static_cast<size_t>(i)];
      ++transfers_;
      if (take_cycles_ > 0) e.Compute(p, take_cycles_);
      if (procs_ == 1 || expected * procs_ <= left) {
        e.Ops(p, &t.body, true);
        e.Then(p, kTake, static_cast<int64_t>(s));
        return;
      }
      const int pieces = 4 * procs_;
      const uint64_t cost = ComputeCycles(t.body);
      splits_.push_back({pieces, {}});
      ++split_count_;
      for (int k = 0; k < pieces; ++k)
        pool_.push_back({static_cast<int64_t>(splits_.size() - 1),
                         cost / pieces + (static_cast<uint64_t>(k) < cost % pieces ? 1 : 0)});
      e.Then(p, kTake, static_cast<int64_t>(s));
      return;
    }
    e.Arrive(p, 2);  // every transfer of this shot is done
    e.Then(p, kShot, static_cast<int64_t>(s + 1));
  }

  const SimWorkload& w_;
  int procs_;
  uint64_t take_cycles_;
  std::vector<int64_t> last_cost_;
  std::vector<std::pair<int64_t, int>> order_;  // (expected cycles, transfer)
  size_t next_ = 0;
  int64_t left_ = 0, current_ = 0, transfers_ = 0;
  std::vector<std::pair<int64_t, uint64_t>> pool_;  // (split, cycles)
  std::deque<Split> splits_;
  size_t split_count_ = 0;
};

}  // namespace

SimResult Simulate(const SimWorkload& w, int threads, const SimMachine& machine) {
  SimEngine engine(threads, machine, w.lures);
  SimResult r;
  r.threads = threads;
  uint64_t parallel = 0;
  if (w.variant == "transfer") {
    TransferProtocol p(w, threads);
    parallel = engine.Run(p);
    r.transfers = p.transfers();
    r.delayed_selections = p.delayed();
  } else if (w.variant == "emitter") {
    EmitterProtocol p(w);
    parallel = engine.Run(p);
    r.delayed_selections = p.delayed();
    for (const SimShot& s : w.shots)
      for (const SimOp& op : s.body)
        r.transfers += op.kind == SimOpKind::kMark && op.mark == static_cast<uint8_t>(TraceKind::kTransfer) &&
                       op.code == 0;
  } else {
    ElementProtocol p(w, threads, machine.take_cycles);
    parallel = engine.Run(p);
    r.transfers = p.transfers();
    r.splits = p.splits();
  }
  r.shots = static_cast<int64_t>(w.shots.size());
  r.counts = engine.counts();
  r.cycles = w.serial_cycles + parallel;
  r.seconds = static_cast<double>(r.cycles) / w.cycles_per_second;
  return r;
}

}  // namespace hrad
