// The discrete-event core of `hrad simulate`: P virtual processors, each running a program
// of pieces (a workload's compute stretches and lock operations) and protocol calls, in
// global time order. Mutexes behave as glibc's: a release frees the lock and wakes the
// longest waiter, who tries again `handoff` cycles later; whoever asks meanwhile takes the
// lock first (barging) and the woken one waits again. A condition wakes its waiters
// `handoff` cycles after the notify; a barrier lets all go when the last arrives, the waiters
// `wakeup` cycles later. Every cycle of every processor is
// in one bucket: compute, lock wait by class, idle (waiting for a task or at a barrier
// inside the run), or the final barrier, so the buckets add up to P x the simulated time.
// With a calibration, a critical section whose mutex was last held by another processor
// starts later by its class's migration cycles, every release on a shared machine costs the
// releaser its class's release cycles, and a release (or notify) that wakes a waiter costs
// the releaser its class's wake cycles (task manager's for a notify); each a bucket of its
// own. The handoff is drawn from the calibration's measured distribution (a fixed seed: a
// simulation repeats exactly), or is one constant.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <queue>
#include <vector>

#include "bench/sim_workload.h"
#include "solver/sync.h"

namespace hrad {

struct SimCounts {
  uint64_t compute = 0, idle = 0, final_barrier = 0;
  std::array<uint64_t, kLockClasses> lock_wait{}, acquisitions{}, contended{};
  // Sharing: cache-line migration (the last holder another processor) and the sections'
  // slow-down on a shared machine (P > 1), by lock class.
  std::array<uint64_t, kLockClasses> migration{};
  std::array<uint64_t, kLockClasses> wake{};       // releases that woke a waiter, by class
  int64_t lures = 0;  // receiver sections run into a lure because the lock was taken
};

// What the machine adds when work is shared (sim_workload.h's SimCalibration).
struct SimMachine {
  uint64_t handoff_cycles = 0;           // when handoff_quantiles is empty
  std::vector<uint64_t> handoff_quantiles;  // equally likely handoffs (SimCalibration's)
  std::array<uint64_t, kLockClasses> migration_cycles{};
  std::array<uint64_t, kLockClasses> release_cycles{};  // every release, when P > 1
  std::array<uint64_t, kLockClasses> wake_cycles{};
  std::array<uint64_t, kLockClasses> shared_cycles{};  // every section, when P > 1
  uint64_t wakeup_cycles = 0;  // a barrier's waiters run this long after the last arrival
  uint64_t take_cycles = 0;    // the element level: every take of a transfer, when P > 1
};

class SimEngine;

// A variant's protocol: called when a processor's program reaches one of its calls.
class SimProtocol {
 public:
  virtual ~SimProtocol() = default;
  virtual void Start(SimEngine& engine, int proc) = 0;
  virtual void Call(SimEngine& engine, int proc, int tag, int64_t arg) = 0;
};

class SimEngine {
 public:
  // `lures`: a receiver section whose lock is taken runs without it (into a lure) instead
  // of waiting, as the receive protocol's try_lock does.
  SimEngine(int procs, const SimMachine& machine, bool lures);

  // Program steps for `proc`, run before whatever it had left, in the order added.
  void Ops(int proc, const SimOps* ops, bool receive = false);
  void Compute(int proc, uint64_t cycles);
  void Acquire(int proc, uint32_t mutex, LockClass c);
  void Release(int proc, uint32_t mutex, LockClass c);
  void Then(int proc, int tag, int64_t arg = 0);
  // Releases `mutex` and waits on `condition` in one step, as a condition variable does: a
  // notify can come no sooner than the release (the release's own costs, release and wake
  // cycles, are paid before the wait begins).
  void ReleaseAndWait(int proc, uint32_t mutex, LockClass c, int condition);
  void Arrive(int proc, int barrier);
  // Wakes every processor waiting on `condition`.
  void NotifyAll(int proc, int condition);

  uint64_t now(int proc) const { return procs_[proc].now; }
  int procs() const { return static_cast<int>(procs_.size()); }

  // Runs to the end; the simulated time in cycles (the last processor's finish).
  uint64_t Run(SimProtocol& protocol);
  const SimCounts& counts() const { return counts_; }

 private:
  enum class Step : uint8_t { kOps, kOp, kCall, kWait, kArrive };
  struct Item {
    Step step = Step::kOp;
    bool receive = false;
    bool retry = false;  // kOp: a woken waiter's acquisition again
    const SimOp* cur = nullptr;
    const SimOp* end = nullptr;
    SimOp op;
    int tag = 0;
    int64_t arg = 0;
  };
  struct Proc {
    uint64_t now = 0, since = 0;
    std::deque<Item> program;
    std::vector<Item> added;  // steps added by the call being made, put in front after it
    bool in_call = false;
    bool blocked = false;
    std::vector<uint32_t> lured;  // receiver mutexes whose section runs into a lure
  };
  struct Mutex {
    int owner = -1;
    int last = -1;  // the last processor that held it
    std::deque<int> waiters;
  };
  void Add(int proc, Item item);
  // Runs `proc` until it blocks, advances its clock, or ends; false once it ended.
  void Advance(int proc, SimProtocol& protocol);
  // 0: blocked; 1: acquired; 2: acquired, later by a migration (the clock moved). `retry`:
  // a woken waiter's second try (counted once).
  int DoAcquire(int proc, const SimOp& op, bool receive, bool retry);
  uint64_t Migration(Mutex& m, int proc, uint8_t c);
  // The cycles the release cost the releaser (waking a waiter).
  uint64_t DoRelease(int proc, const SimOp& op);
  Mutex& MutexFor(uint32_t id);
  // One handoff: the constant, or a draw from the measured quantiles.
  uint64_t Handoff();
  void Ready(int proc) { ready_.push({procs_[proc].now, proc}); }

  std::vector<Proc> procs_;
  SimMachine machine_;
  bool lures_;
  std::vector<Mutex> mutexes_;  // by number (the workload numbers them densely, across classes)
  std::vector<std::vector<int>> conditions_;
  std::vector<std::vector<int>> barriers_;
  std::priority_queue<std::pair<uint64_t, int>, std::vector<std::pair<uint64_t, int>>,
                      std::greater<>>
      ready_;
  SimCounts counts_;
  uint64_t draw_ = 0x9e3779b97f4a7c15ULL;  // SplitMix64's state
};

}  // namespace hrad
