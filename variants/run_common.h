// Start-up and wrap-up every parallel variant shares.
#pragma once

#include <chrono>
#include <memory>
#include <string_view>

#include "variants/arena.h"
#include "variants/scheduler.h"
#include "variants/shared_state.h"
#include "variants/worker_pool.h"

namespace hrad {

// The scheduler options name; throws std::invalid_argument (a usage error) if it does not
// schedule this variant.
std::unique_ptr<Scheduler> MakeScheduler(const VariantOptions& options, std::string_view variant);

// The instant a run starts, on both clocks.
struct RunStart {
  std::chrono::steady_clock::time_point time = std::chrono::steady_clock::now();
  uint64_t cycles = ReadCycles();
};

// Direct light and emission (single-threaded, on the core's own allocator).
void InitializeCore(Solver& core);

// Fills the statistics after the workers stopped: merges stragglers, counts, memory; hands
// the arenas to the core, which keeps them as long as its hierarchies.
VariantStats FinishRun(SharedState& state, std::vector<Worker>& workers,
                       std::vector<WorkerCounters>& counters, Arenas& arenas, int64_t shots,
                       const RunStart& start);

// Progress to the probe at most twice a second, from whichever worker gets there.
class ProgressClock {
 public:
  explicit ProgressClock(std::chrono::steady_clock::time_point start) : start_(start) {}
  void Maybe(Probe& probe, SharedState& state, int64_t shots);

 private:
  std::chrono::steady_clock::time_point start_;
  std::atomic<int64_t> last_ms_{0};
};

}  // namespace hrad
