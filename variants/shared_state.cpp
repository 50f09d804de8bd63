// The receive protocol: receiver locks, the emitter lock, lures and the sorted list.
#include "variants/shared_state.h"

#include <algorithm>
#include <thread>

namespace hrad {

SharedSortedList::SharedSortedList(int size, QueueKind kind, int writers)
    : kind_(kind), keys_(size), writers_(std::max(1, writers)), deltas_(new Delta[writers_]) {
  for (auto& k : keys_) k.store(0.0, std::memory_order_relaxed);
}

void SharedSortedList::Update(int id, double key, int writer) {
  if (kind_ == QueueKind::kNaive) {
    std::lock_guard<InstrumentedMutex> lock(lock_);
    const double old = keys_[id].load(std::memory_order_relaxed);
    ordered_.erase({-old, id});
    ordered_.insert({-key, id});
    keys_[id].store(key, std::memory_order_relaxed);
    total_.store(total_.load(std::memory_order_relaxed) + key - old, std::memory_order_relaxed);
    return;
  }
  // Loads and stores, not read-modify-writes: a locked instruction here waited for every
  // store of the transfer before it to reach the cache (3.8 % of a furnished floor's run on
  // 2 threads, with the receiver lock's release).
  const double old = keys_[id].load(std::memory_order_relaxed);
  keys_[id].store(key, std::memory_order_relaxed);
  std::atomic<double>& d = deltas_[writer].sum;
  d.store(d.load(std::memory_order_relaxed) + key - old, std::memory_order_relaxed);
}

double SharedSortedList::Total() const {
  double t = total_.load(std::memory_order_relaxed);
  if (kind_ != QueueKind::kNaive)
    for (int i = 0; i < writers_; ++i) t += deltas_[i].sum.load(std::memory_order_relaxed);
  return t;
}

void SharedSortedList::Resum() {
  double t = 0;
  for (const auto& k : keys_) t += k.load(std::memory_order_relaxed);
  total_.store(t, std::memory_order_relaxed);
  for (int i = 0; i < writers_; ++i) deltas_[i].sum.store(0, std::memory_order_relaxed);
}

SharedState::SharedState(Solver& core, const VariantOptions& options)
    : core_(core),
      options_(options),
      surfaces_(new Surface[core.patch_count()]),
      list_(core.patch_count(), options.queue, options.threads) {
  for (int i = 0; i < core.patch_count(); ++i) list_.Update(i, core.UnshotPower(i, core.root(i)), 0);
  list_.Resum();
  initial_unshot_ = list_.Total();
}

namespace {
void AtomicAdd(std::atomic<double>& a, double x) {
  double v = a.load(std::memory_order_relaxed);
  while (!a.compare_exchange_weak(v, v + x, std::memory_order_relaxed)) {
  }
}
}  // namespace

double SharedState::Convergence() const {
  const double remaining =
      std::max(0.0, list_.Total() + pending_power_.load(std::memory_order_relaxed));
  return initial_unshot_ > 0 ? 1 - remaining / initial_unshot_ : 1.0;
}

void SharedState::BeginEmitter(int emitter) {
  // Under its receiver lock: a transfer into it still running finishes first, and every
  // later one sees the flag (receivers test it with the lock held).
  Surface& s = surfaces_[emitter];
  std::lock_guard<InstrumentedSpinLock> lock(s.lock);
  core_.Flush(emitter, core_.root(emitter));  // its subtree is read by the copies
  core_.RepayDebt(emitter, core_.root(emitter));
  s.shooting.store(true, std::memory_order_release);
  if (WorkerCounters* w = CurrentWorkerCounters()) {
    const uint64_t now = ReadCycles();
    w->Trace(TraceKind::kShot, emitter, 0, now, now, 0);
  }
}

void SharedState::FinishEmitter(int emitter, Worker& w) { Finish(emitter, w, nullptr); }

void SharedState::Finish(int emitter, Worker& w, Detached* detached) {
  Surface& s = surfaces_[emitter];
  if (w.counters) {
    const uint64_t now = ReadCycles();
    w.counters->Trace(TraceKind::kShot, emitter, 0, now, now, 1);
  }
  s.lock.lock();
  // While it was shooting nothing arrived: its root still holds what it shot.
  const Rgb shot = core_.UnshotPowerRgb(emitter, core_.root(emitter));
  Rgb delivered;
  for (int c = 0; c < kChannels; ++c)
    delivered[c] = s.delivered[c].exchange(0, std::memory_order_relaxed);
  core_.ClearUnshot(emitter, core_.root(emitter));
  if (detached != nullptr) {
    detached->shot = shot;
    detached->delivered = delivered;
  } else {
    core_.Owe(emitter, core_.SettleShot(shot, delivered));
  }
  s.shooting.store(false, std::memory_order_release);
  ReleaseReceiver(emitter, w);
}

SharedState::Detached SharedState::DetachCopy(int emitter, Worker& w) {
  w.copy->MakeIndependent(core_.root(emitter), w.ctx, w.copies);
  // Its power leaves its key now but reaches the deferred receivers only later: count it
  // as pending until then, so the run does not stop early.
  Detached d;
  d.power = list_.Key(emitter);
  AtomicAdd(pending_power_, d.power);
  Finish(emitter, w, &d);
  return d;
}

void SharedState::EndDetached(int emitter, const Detached& shot) {
  const Rgb excess = core_.SettleShot(shot.shot, shot.delivered);
  if (excess[0] > 0 || excess[1] > 0 || excess[2] > 0) {
    // What it owes is its own, apart from its light: the emitter may be shooting again.
    std::lock_guard<InstrumentedSpinLock> lock(surfaces_[emitter].lock);
    core_.Owe(emitter, excess);
  }
  AtomicAdd(pending_power_, -shot.power);
}

bool SharedState::Receive(int emitter, Element* copy, int receiver, Worker& w, Rgb* delivered) {
  auto deliver = [&](const Rgb& incident) {
    if (delivered != nullptr) {
      for (int c = 0; c < kChannels; ++c) (*delivered)[c] += incident[c];
    } else {
      for (int c = 0; c < kChannels; ++c) AtomicAdd(surfaces_[emitter].delivered[c], incident[c]);
    }
  };
  Surface& s = surfaces_[receiver];
  bool use_lure = false;
  if (options_.lures) {
    if (s.shooting.load(std::memory_order_acquire)) {
      use_lure = true;
    } else if (receiver == next_hint_.load(std::memory_order_relaxed)) {
      use_lure = true;  // keep it free: it is about to be shot
      ++w.lures.heuristic;
    } else if (!s.lock.try_lock()) {
      use_lure = true;
    } else if (s.shooting.load(std::memory_order_acquire)) {
      s.lock.unlock();  // became an emitter before we got its lock
      use_lure = true;
    }
  } else {
    s.lock.lock();
    if (s.shooting.load(std::memory_order_acquire)) {
      s.lock.unlock();
      return false;
    }
  }
  if (!use_lure) {
    core_.Transfer(emitter, copy, receiver, core_.root(receiver), w.ctx);
    core_.RecordIncident(receiver, w.ctx.incident);
    deliver(w.ctx.incident);
    ReleaseReceiver(receiver, w);
    return true;
  }
  Lure lure = MakeLure(core_, receiver, *w.ctx.allocator);
  if (w.counters) {
    const uint64_t now = ReadCycles();
    w.counters->Trace(TraceKind::kLure, emitter, receiver, now, now);
  }
  w.ctx.receiver_source = core_.root(receiver);
  core_.Transfer(emitter, copy, receiver, lure.root, w.ctx);
  w.ctx.receiver_source = nullptr;
  lure.incident = w.ctx.incident;
  deliver(lure.incident);
  ++w.lures.lures;
  if (!s.shooting.load(std::memory_order_acquire) && s.lock.try_lock()) {
    if (!s.shooting.load(std::memory_order_acquire)) {
      MergeLure(core_, lure, *w.ctx.allocator);
      ++w.lures.merged_directly;
      ReleaseReceiver(receiver, w);
      return true;
    }
    s.lock.unlock();
  }
  const double power = LurePower(core_, lure);
  {
    std::lock_guard<InstrumentedSpinLock> lock(s.pending_lock);
    s.pending.push_back(lure);
    s.pending_powers.push_back(power);
    AtomicAdd(pending_power_, power);
    s.pending_count.fetch_add(1, std::memory_order_release);
  }
  // The holder may have released before seeing it: try once more, so it is not stranded.
  TryDrain(receiver, w);
  return true;
}

void SharedState::TryDrain(int receiver, Worker& w) {
  Surface& s = surfaces_[receiver];
  if (s.pending_count.load(std::memory_order_acquire) == 0) return;
  if (s.shooting.load(std::memory_order_acquire) || !s.lock.try_lock()) return;
  if (s.shooting.load(std::memory_order_acquire)) {  // became an emitter meanwhile
    s.lock.unlock();
    return;
  }
  ReleaseReceiver(receiver, w);
}

void SharedState::ReleaseReceiver(int receiver, Worker& w) {
  Surface& s = surfaces_[receiver];
  for (;;) {
    std::vector<Lure> pending;
    std::vector<double> powers;
    if (s.pending_count.load(std::memory_order_acquire) > 0) {
      std::lock_guard<InstrumentedSpinLock> lock(s.pending_lock);
      pending.swap(s.pending);
      powers.swap(s.pending_powers);
      s.pending_count.store(0, std::memory_order_release);
    }
    for (Lure& l : pending) {
      MergeLure(core_, l, *w.ctx.allocator);
      ++w.lures.merged_pending;
    }
    {
      const PhaseScope phase(Phase::kPushPull);
      core_.PushPull(receiver, core_.root(receiver));
      list_.Update(receiver, core_.UnshotPower(receiver, core_.root(receiver)), w.id);
    }
    // After the key has them: the total never misses them in between.
    for (double p : powers) AtomicAdd(pending_power_, -p);
    s.lock.unlock();
    // Lures that arrived after the swap found the lock taken: take them now if we can.
    if (s.pending_count.load(std::memory_order_acquire) == 0 ||
        s.shooting.load(std::memory_order_acquire) || !s.lock.try_lock())
      return;
    if (s.shooting.load(std::memory_order_acquire)) {
      s.lock.unlock();
      return;
    }
  }
}

bool SharedState::MergeRemaining(Worker& w) {
  bool any = false;
  for (int i = 0; i < core_.patch_count(); ++i) {
    Surface& s = surfaces_[i];
    if (s.pending_count.load(std::memory_order_acquire) == 0) continue;
    any = true;
    s.lock.lock();
    ReleaseReceiver(i, w);
  }
  return any;
}

}  // namespace hrad
