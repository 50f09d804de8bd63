// What the machine adds to a traced workload when it is shared, measured on a trace of two or
// more workers: `hrad simulate --calibrate`.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bench/sim_workload.h"
#include "bench/trace_file.h"
#include "solver/sync.h"

namespace hrad {

// What a trace of two or more workers says the machine adds to the work when it is shared:
// the lock handoff (from the release that woke a waiter to the waiter holding the lock; its
// distribution, which on a VM has a slow mode ten times the fast one) and, per lock class, the
// cache-line migration a critical section pays when the mutex's last holder was another
// worker (its data were last written on another core): the mean hold, waits excluded, after
// another worker's minus after its own (holds exclusive of the sections nested inside);
// and the wake-up a release pays when a waiter is
// queued (a futex wake): the releaser's mean gap to its next step after such a release,
// minus after one nobody waited for. A 1-thread trace has none of them.
struct SimCalibration {
  std::string from;  // the trace measured, or why none
  std::string scene;  // the calibration trace's scene and surfaces
  int patches = 0;
  uint64_t handoff_cycles = 0;  // the mean, gaps past 1 ms left out (0 with fewer than 20)
  uint64_t handoff_median_cycles = 0;
  int64_t handoffs = 0, handoff_outliers = 0;
  // The handoffs' distribution as kHandoffQuantiles quantiles (at (i + 0.5) / n), gaps past
  // 1 ms left out; empty with fewer than 20. A barging worker takes the lock while the woken
  // one is still waking: with one mean latency the model makes the slow wakes fast and the
  // barging rare (office-floor, naive list, 2 threads: the median 2,289 cycles, the mean
  // 2,961; recorded beside a background compile, the median 2,373, the mean 9,049, a fifth
  // of the wakes past 16,000).
  static constexpr int kHandoffQuantiles = 256;
  std::vector<uint64_t> handoff_quantiles;
  // A waiter woken by another worker's arrival (a barrier): from the arrival that let it go
  // (another worker's idle stretch starting inside its own and at most a tenth as long) to
  // its own stretch's end; the mean, gaps past 1 ms left out (0 with fewer than 20).
  uint64_t wakeup_cycles = 0;
  int64_t wakeups = 0;
  std::array<uint64_t, kLockClasses> migration_cycles{};  // 0 with fewer than 20 of either
  std::array<double, kLockClasses> same_hold{}, other_hold{};
  std::array<int64_t, kLockClasses> same_count{}, other_count{};
  std::array<uint64_t, kLockClasses> wake_cycles{};  // 0 with fewer than 20 of either
  // Set against a 1-thread workload of the same scene (CalibrateFor): every critical section
  // of the class costs this much more when the machine is shared at all, the mean hold after
  // the same worker's on the calibration trace less the workload's own mean hold.
  std::array<uint64_t, kLockClasses> shared_cycles{};
  // Set the same way: every release of the class costs the releaser this much more when the
  // machine is shared, the mean gap after a release that woke nobody on the calibration
  // trace less the workload's own mean gap after a release (office-floor's naive list: 230
  // cycles; recorded beside a background compile, 2,095 on 2 threads against 397 on 1: the
  // list's lines fetched back after the other core took them, outside the section).
  std::array<uint64_t, kLockClasses> release_cycles{};
  std::array<double, kLockClasses> after_wake{}, after_quiet{};
  std::array<int64_t, kLockClasses> woke_count{}, quiet_count{};
  // The element level's take (TakeGaps): on the calibration trace the mean gap between two
  // whole transfers a worker runs in a row (a receiver's finish and the next take, which
  // write counters every worker shares: the next receiver's index, the work left, the
  // delivered power), and, set by CalibrateFor against a 1-thread element workload of the
  // same scene, what a take costs more when the machine is shared: that gap less the
  // workload's own (office-floor: 563 cycles on 2 threads against 128 on 1).
  double take_gap = 0;
  int64_t take_gaps = 0;
  uint64_t take_cycles = 0;
};
// Null (and `why`) when the trace is not whole or has one worker.
std::optional<SimCalibration> Calibrate(const Trace& trace, std::string* why);

// Sets `c.shared_cycles`, `c.release_cycles` and `c.take_cycles` for simulating the 1-thread
// workload `w` (nothing for another).
void CalibrateFor(const SimWorkload& w, SimCalibration& c);

}  // namespace hrad
