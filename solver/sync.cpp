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

double CyclesPerSecond() {
  static const double rate = [] {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const uint64_t c0 = ReadCycles();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const uint64_t c1 = ReadCycles();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    return c1 > c0 && s > 0 ? static_cast<double>(c1 - c0) / s : 1e9;
  }();
  return rate;
}

}  // namespace hrad
