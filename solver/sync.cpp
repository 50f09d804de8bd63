// Lock class and phase names, the per-thread counter slot and TSC calibration.
#include "solver/sync.h"

#include <chrono>
#include <thread>

namespace hrad {
namespace {
thread_local WorkerCounters* tls_counters = nullptr;
}  // namespace

const char* LockClassName(LockClass c) {
  switch (c) {
    case LockClass::kTaskManager: return "task_manager";
    case LockClass::kSortedList: return "sorted_list";
    case LockClass::kReceiver: return "receiver";
    case LockClass::kPendingLures: return "pending_lures";
    case LockClass::kAllocator: return "allocator";
    case LockClass::kTaskDeque: return "task_deque";
    case LockClass::kEmitterSelection: return "emitter_selection";
    case LockClass::kCount: break;
  }
  return "?";
}

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kScheduling: return "scheduling";
    case Phase::kReceivers: return "receivers";
    case Phase::kCopy: return "copy";
    case Phase::kTransfer: return "transfer";
    case Phase::kLureMerge: return "lure_merge";
    case Phase::kPushPull: return "push_pull";
    case Phase::kCount: break;
  }
  return "?";
}

WorkerCounters* CurrentWorkerCounters() { return tls_counters; }
void SetCurrentWorkerCounters(WorkerCounters* counters, int worker) {
  tls_counters = counters;
  if (counters != nullptr && counters->trace == nullptr && trace::Active())
    counters->trace = trace::NewBuffer(worker);
}

namespace {
// Both clocks when the process started: the TSC's rate is measured over the process's whole
// life up to the first question, not over a sleep of its own (which added 20 ms to every
// run's process time: 3 % of a half-second solve, and the speed-ups are taken on the
// whole process).
struct ClockMark {
  std::chrono::steady_clock::time_point time = std::chrono::steady_clock::now();
  uint64_t cycles = ReadCycles();
};
const ClockMark kProcessStart;
constexpr std::chrono::milliseconds kMinCalibration{20};
}  // namespace

double CyclesPerSecond() {
  static const double rate = [] {
    using Clock = std::chrono::steady_clock;
    // A process asking within 20 ms of its start waits out the rest, as before.
    if (const auto since = Clock::now() - kProcessStart.time; since < kMinCalibration)
      std::this_thread::sleep_for(kMinCalibration - since);
    const uint64_t c1 = ReadCycles();
    const double s = std::chrono::duration<double>(Clock::now() - kProcessStart.time).count();
    return c1 > kProcessStart.cycles && s > 0
               ? static_cast<double>(c1 - kProcessStart.cycles) / s
               : 1e9;
  }();
  return rate;
}

}  // namespace hrad
