// Named, instrumented synchronisation: every lock belongs to a class, and each worker thread
// counts, per class, acquisitions, contended acquisitions, cycles waited and cycles held,
// read from the invariant TSC (no system call on the hot path). Counters live in
// per-worker, cache-line aligned slots and are merged once after the timed region: the
// paper's R10000 cycle-counter instrumentation.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "solver/trace.h"

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace hrad {

enum class LockClass : uint8_t {
  kTaskManager,  // the shared queue of (emitter, receiver) transfers
  kSortedList,   // the list of surfaces by unshot power
  kReceiver,     // one surface's hierarchy while it receives
  kPendingLures, // one surface's list of lures waiting to be merged
  kAllocator,    // the global element heap
  kTaskDeque,    // one worker's deque of transfers (stealing scheduler)
  kEmitterSelection,  // choosing and finishing emitters (stealing and tbb schedulers)
  kCount
};
inline constexpr int kLockClasses = static_cast<int>(LockClass::kCount);
const char* LockClassName(LockClass c);

// Invariant TSC, serialisation-free: cheap enough for every lock operation.
inline uint64_t ReadCycles() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return 0;
#endif
}

struct LockCounters {
  uint64_t acquisitions = 0;
  uint64_t contended = 0;
  uint64_t wait_cycles = 0;
  uint64_t hold_cycles = 0;

  LockCounters& operator+=(const LockCounters& o) {
    acquisitions += o.acquisitions;
    contended += o.contended;
    wait_cycles += o.wait_cycles;
    hold_cycles += o.hold_cycles;
    return *this;
  }
};

// What a worker is doing when it is neither waiting on a lock nor idle. Each of its cycles
// from start to stop is charged to exactly one phase (the innermost PhaseScope's), one lock
// class's wait, or idle: the accounting of variants/time_account.h.
enum class Phase : uint8_t {
  kScheduling,  // the task loop itself: choosing emitters, queue bookkeeping, the rest
  kReceivers,   // finding a shot's receivers (culling's rays)
  kCopy,        // emitter copies: made, made independent, freed
  kTransfer,    // refining and gathering transfers, into the receiver or a lure
  kLureMerge,   // merging lures into their receiver, weighing pending ones
  kPushPull,    // push/pull of a receiver's hierarchy and its sorted-list key
  kCount
};
inline constexpr int kPhases = static_cast<int>(Phase::kCount);
const char* PhaseName(Phase p);

// One worker's counters: locks by class, and where its time went.
struct alignas(64) WorkerCounters {
  std::array<LockCounters, kLockClasses> locks{};
  std::array<uint64_t, kPhases> phase_cycles{};  // exclusive of lock waits and idle
  uint64_t idle_task_cycles = 0;                 // waiting for a task
  uint64_t idle_barrier_cycles = 0;              // waiting at the final barrier
  uint64_t busy_cycles = 0;                      // from start to stop, minus idle
  uint64_t tasks = 0;                // units of work taken: transfers, or shots (emitter level)
  uint64_t steals = 0;               // of those, taken from another worker's deque
  uint64_t start_cycles = 0, stop_cycles = 0;
  TraceBuffer* trace = nullptr;  // this worker's events when the run is traced, else null

  // Idle for a task from t0 to t1 (a wait none of the waits below counts).
  void AddIdle(uint64_t t0, uint64_t t1) {
    idle_task_cycles += t1 - t0;
    if (trace) trace->Add(MakeTraceEvent(TraceKind::kIdle, 0, t0, t0, t1));
  }
  void Trace(TraceKind kind, uint32_t a, uint32_t b, uint64_t start, uint64_t end,
             uint8_t code = 0) {
    if (trace) trace->Add(MakeTraceEvent(kind, code, start, start, end, a, b));
  }

  // The phase clock. Waits (lock waits, idle) are added to their counters once they end,
  // always inside one phase: an interval's phase gets the interval minus the waits added
  // during it.
  uint64_t LockWaitCycles() const {
    uint64_t w = 0;
    for (const LockCounters& l : locks) w += l.wait_cycles;
    return w;
  }
  uint64_t WaitCycles() const { return idle_task_cycles + LockWaitCycles(); }
  // Starts (or, after a stretch outside the run, resumes) the clock in the base phase.
  void StartClock(uint64_t now) {
    phase_ = Phase::kScheduling;
    phase_since_ = now;
    waits_at_since_ = WaitCycles();
  }
  // Charges the interval since the last switch to the current phase and makes `next`
  // current; returns the phase it left.
  Phase SwitchPhase(Phase next, uint64_t now = ReadCycles()) {
    const uint64_t waits = WaitCycles();
    const uint64_t span = now - phase_since_, waited = waits - waits_at_since_;
    phase_cycles[static_cast<int>(phase_)] += span > waited ? span - waited : 0;
    // Traced: every phase but scheduling (the rest of the worker's clock) and transfer (its
    // transfer events cover it): two events fewer per transfer, half of a trace's size.
    if (trace && span > 0 && phase_ != Phase::kScheduling && phase_ != Phase::kTransfer)
      trace->Add(MakeTraceEvent(TraceKind::kPhase, static_cast<uint8_t>(phase_), phase_since_,
                                phase_since_, now));
    phase_since_ = now;
    waits_at_since_ = waits;
    const Phase previous = phase_;
    phase_ = next;
    return previous;
  }
  Phase phase() const { return phase_; }

 private:
  Phase phase_ = Phase::kScheduling;
  uint64_t phase_since_ = 0, waits_at_since_ = 0;
};

// The counters the calling thread records into; a thread without a slot (not a worker of
// a measured run) records nothing. Set by the variants' worker start-up.
WorkerCounters* CurrentWorkerCounters();
// `worker`: the slot's index in the run, which numbers its trace buffer when traced.
void SetCurrentWorkerCounters(WorkerCounters* counters, int worker = 0);

// Charges the calling worker's cycles to `p` for the scope's lifetime (nested scopes take
// over and give back). Outside a measured worker it does nothing.
class PhaseScope {
 public:
  // Already in `p` (a scope nested in one of its own phase), it does nothing: the interval
  // stays whole, one trace event rather than three.
  explicit PhaseScope(Phase p) : w_(CurrentWorkerCounters()) {
    if (w_ != nullptr && w_->phase() == p) w_ = nullptr;
    if (w_ != nullptr) previous_ = w_->SwitchPhase(p);
  }
  ~PhaseScope() {
    if (w_ != nullptr) w_->SwitchPhase(previous_);
  }
  PhaseScope(const PhaseScope&) = delete;
  PhaseScope& operator=(const PhaseScope&) = delete;

 private:
  WorkerCounters* w_;
  Phase previous_ = Phase::kScheduling;
};

// Records one event of the calling worker from construction to destruction, when traced.
class TraceScope {
 public:
  TraceScope(TraceKind kind, int a, int b, uint8_t code = 0) : w_(CurrentWorkerCounters()) {
    if (w_ != nullptr && w_->trace != nullptr) {
      start_ = ReadCycles();
      kind_ = kind, a_ = static_cast<uint32_t>(a), b_ = static_cast<uint32_t>(b), code_ = code;
    } else {
      w_ = nullptr;
    }
  }
  ~TraceScope() {
    if (w_ != nullptr) w_->Trace(kind_, a_, b_, start_, ReadCycles(), code_);
  }
  TraceScope(const TraceScope&) = delete;
  TraceScope& operator=(const TraceScope&) = delete;

 private:
  WorkerCounters* w_;
  uint64_t start_ = 0;
  TraceKind kind_ = TraceKind::kTransfer;
  uint32_t a_ = 0, b_ = 0;
  uint8_t code_ = 0;
};

// A test-and-test-and-set lock whose release is a plain store: no locked instruction (on
// x86, no wait for the store buffer to drain) at the end of a critical section. Waiters spin
// briefly, then yield. For locks held a few microseconds at most and rarely waited for: the
// receivers' (with lures, only tried, except by an emitter's begin and finish).
class SpinLock {
 public:
  bool try_lock() {
    return !locked_.load(std::memory_order_relaxed) &&
           !locked_.exchange(true, std::memory_order_acquire);
  }
  void lock() {
    for (int spins = 0; !try_lock(); ++spins) {
      if (spins < kSpins) {
#if defined(__x86_64__) || defined(__i386__)
        _mm_pause();
#endif
      } else {
        std::this_thread::yield();  // the holder may be waiting for this core
      }
    }
  }
  void unlock() { locked_.store(false, std::memory_order_release); }

 private:
  static constexpr int kSpins = 128;
  std::atomic<bool> locked_{false};
};

// A lock (std::mutex by default) that counts, for its class, into the calling worker's slot.
template <class Lockable>
class InstrumentedLock {
 public:
  explicit InstrumentedLock(LockClass c = LockClass::kReceiver) : class_(c) {}
  InstrumentedLock(const InstrumentedLock&) = delete;
  InstrumentedLock& operator=(const InstrumentedLock&) = delete;

  void lock() {
    WorkerCounters* w = CurrentWorkerCounters();
    if (mutex_.try_lock()) {
      if (w) ++w->locks[Index()].acquisitions;
      acquired_at_ = requested_at_ = ReadCycles();
    } else {
      const uint64_t t0 = ReadCycles();
      mutex_.lock();
      if (w) {
        LockCounters& c = w->locks[Index()];
        ++c.acquisitions;
        ++c.contended;
        c.wait_cycles += ReadCycles() - t0;
      }
      acquired_at_ = ReadCycles();
      requested_at_ = t0;
    }
    tried_ = false;
  }
  bool try_lock() {
    if (!mutex_.try_lock()) return false;
    if (WorkerCounters* w = CurrentWorkerCounters()) ++w->locks[Index()].acquisitions;
    acquired_at_ = requested_at_ = ReadCycles();
    tried_ = true;
    return true;
  }
  void unlock() {
    const uint64_t now = ReadCycles(), held = now - acquired_at_;
    WorkerCounters* w = CurrentWorkerCounters();
    if (w == nullptr) {
      mutex_.unlock();
      return;
    }
    w->locks[Index()].hold_cycles += held;
    if (w->trace == nullptr) {
      mutex_.unlock();
      return;
    }
    // Traced: the holder numbers the mutex the first time; the event is written after the
    // release, so that recording it does not lengthen the critical section.
    if (trace_id_ == 0) trace_id_ = trace::NextObject();
    TraceEvent e = MakeTraceEvent(TraceKind::kLock, static_cast<uint8_t>(class_),
                                  requested_at_, acquired_at_, now, trace_id_);
    e.reserved = tried_ ? 1 : 0;
    mutex_.unlock();
    w->trace->Add(e);
  }
  LockClass lock_class() const { return class_; }

 private:
  int Index() const { return static_cast<int>(class_); }
  Lockable mutex_;
  LockClass class_;
  uint64_t acquired_at_ = 0, requested_at_ = 0;  // written only by the holder
  uint32_t trace_id_ = 0;                         // 0 until traced; written by the holder
  bool tried_ = false;                            // taken by try_lock; written by the holder
};
using InstrumentedMutex = InstrumentedLock<std::mutex>;
using InstrumentedSpinLock = InstrumentedLock<SpinLock>;

// Waits on a condition variable for work, as idle time: the wait alone, less the wait to
// re-lock the mutex on waking (which the mutex's lock class counts).
template <class ConditionVariable, class Lock>
void WaitForWork(ConditionVariable& cv, Lock& lock, WorkerCounters& w) {
  const uint64_t locks_before = w.LockWaitCycles();
  const uint64_t t0 = ReadCycles();
  cv.wait(lock);
  const uint64_t t1 = ReadCycles();
  const uint64_t span = t1 - t0, relock = w.LockWaitCycles() - locks_before;
  w.idle_task_cycles += span > relock ? span - relock : 0;
  if (w.trace) w.trace->Add(MakeTraceEvent(TraceKind::kIdle, 0, t0, t0, t1));  // the relock inside it
}

// Cycles per second of the TSC, measured once against the steady clock, from the process's
// start to the first call (at least 20 ms: a process asking sooner waits out the rest).
double CyclesPerSecond();

}  // namespace hrad
