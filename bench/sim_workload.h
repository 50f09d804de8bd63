// What `hrad simulate` replays: a traced run's work with every wait taken out. Each worker's
// trace becomes a straight line of compute stretches and lock operations (the waits, idle
// stretches and barrier waits cut out, so the simulator decides them again), and that line
// is cut into the pieces of the variant's protocol: per shot its selection, receivers,
// transfers and finish, in the order the run shot them.
//
// What the pieces keep is the traced run's: which emitters were shot in which order, every
// transfer's receiver and cost in cycles, every lock operation inside a piece (receiver,
// sorted list, allocator, pending lures) with its hold. What the simulator re-decides is
// the protocol's: when a shot is selected, which processor runs which piece, and every wait.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/trace_file.h"
#include "solver/sync.h"

namespace hrad {

enum class SimOpKind : uint8_t { kCompute, kAcquire, kRelease, kMark };

// One step of a piece. kMark steps carry a trace event kind (`mark`), `code`, `a`, `b` and
// the raw TSC in `cycles`; the simulator skips them.
struct SimOp {
  SimOpKind kind = SimOpKind::kCompute;
  uint8_t lock_class = 0;  // kAcquire, kRelease: a LockClass
  uint8_t mark = 0;        // kMark: a TraceKind
  uint8_t code = 0;        // kMark: the event's code
  uint32_t mutex = 0;      // kAcquire, kRelease: the traced mutex's number (1, 2, …)
  uint32_t b = 0;          // kMark: the event's b (its a is in mutex)
  uint64_t cycles = 0;     // kCompute: cycles; kMark: raw TSC
};
using SimOps = std::vector<SimOp>;
// The compute cycles of a piece (lock holds included, waits not).
uint64_t ComputeCycles(const SimOps& ops);

struct SimTransfer {
  int receiver = -1;
  SimOps body;  // from taking the task to its end: receive (lock or lure), transfer, release
};

struct SimShot {
  int emitter = -1;
  SimOps select;     // under the task-manager (selection) lock: choosing it, BeginEmitter
  SimOps receivers;  // finding its receivers outside that lock (transfer variant, lures on)
  SimOps body;       // emitter: the whole shot after selection; element: a worker's copy set-up
  std::vector<SimTransfer> transfers;  // transfer and element: in the order they were taken
  SimOps finish;     // FinishEmitter (transfer variant)
  // element: worker 0's serial work before the shot (advance) and after culling (plan), and
  // the culling rays, which all workers trace in blocks
  SimOps advance, plan;
  uint64_t culling_cycles = 0;
};

// What a trace of two or more workers says the machine adds to the work when it is shared:
// the lock handoff (from a release to the waiter holding the lock) and, per lock class, the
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
  std::array<uint64_t, kLockClasses> migration_cycles{};  // 0 with fewer than 20 of either
  std::array<double, kLockClasses> same_hold{}, other_hold{};
  std::array<int64_t, kLockClasses> same_count{}, other_count{};
  std::array<uint64_t, kLockClasses> wake_cycles{};  // 0 with fewer than 20 of either
  // Set against a 1-thread workload of the same scene (CalibrateFor): every critical section
  // of the class costs this much more when the machine is shared at all, the mean hold after
  // the same worker's on the calibration trace less the workload's own mean hold.
  std::array<uint64_t, kLockClasses> shared_cycles{};
  std::array<double, kLockClasses> after_wake{}, after_quiet{};
  std::array<int64_t, kLockClasses> woke_count{};
};
// Null (and `why`) when the trace is not whole or has one worker.
std::optional<SimCalibration> Calibrate(const Trace& trace, std::string* why);

struct SimWorkload {
  std::string variant, scene, queue, scheduler, arena, traced_queue, hrad_version;
  bool lures = true;
  int traced_threads = 1;
  int patches = 0;
  double cycles_per_second = 0;
  double measured_wall_seconds = 0;
  uint64_t serial_cycles = 0;   // set-up before the workers and wrap-up after them
  uint64_t section_cycles = 0;  // a task-manager section other than a selection: the mean hold
  uint64_t tail_cycles = 0;     // per task, the worker loop's own work outside the pieces
  std::vector<SimShot> shots;
  nlohmann::json measured;      // the traced run's time account (header "accounting")
  int64_t sorted_list_sections_dropped = 0;  // naive trace simulated as optimized
  // Per lock class: mean exclusive hold (release less acquisition, less the sections nested
  // inside, waits cut out) and acquisitions in the trace.
  std::array<double, kLockClasses> mean_hold{};
  std::array<int64_t, kLockClasses> acquisitions{};
};

// Sets `c.shared_cycles` for simulating the 1-thread workload `w` (nothing for another).
void CalibrateFor(const SimWorkload& w, SimCalibration& c);

// The workload of `trace` for simulating its variant with sorted list `queue` ("" = the
// trace's). Null (and `why`) when the trace cannot be simulated: an unknown variant or
// scheduler, a trace cut short, an optimized trace asked to run naive (its sorted-list
// sections were never recorded), or events that do not follow the protocol.
std::optional<SimWorkload> ExtractWorkload(const Trace& trace, const std::string& queue,
                                           std::string* why);

}  // namespace hrad
