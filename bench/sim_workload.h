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
#include "variants/task_batches.h"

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

struct SimWorkload {
  std::string variant, scene, queue, scheduler, arena, traced_queue, hrad_version;
  bool lures = true;
  bool batches = false;  // the task manager's batches (transfer level; variants/task_manager.h)
  double batch_grain = kTaskBatchGrain;  // their grain (VariantOptions::task_batch_grain)
  int traced_threads = 1;
  int patches = 0;
  double cycles_per_second = 0;
  double measured_wall_seconds = 0;
  uint64_t serial_cycles = 0;   // set-up before the workers and wrap-up after them
  uint64_t section_cycles = 0;  // a task-manager section other than a selection: the mean hold
  uint64_t tail_cycles = 0;     // per visit, the worker loop's own work outside the pieces
  std::vector<SimShot> shots;
  nlohmann::json measured;      // the traced run's time account (header "accounting")
  int64_t sorted_list_sections_dropped = 0;  // naive trace simulated as optimized
  // Per lock class: mean exclusive hold (release less acquisition, less the sections nested
  // inside, waits cut out) and acquisitions in the trace.
  std::array<double, kLockClasses> mean_hold{};
  // Per lock class: the mean gap after a release to the worker's next recorded step.
  std::array<double, kLockClasses> mean_after{};
  std::array<int64_t, kLockClasses> acquisitions{};
  // Element level: the mean gap between two whole transfers a worker runs in a row (TakeGaps):
  // the receiver's finish and the next take, on this (1-thread) trace.
  double take_gap = 0;
  int64_t take_gaps = 0;
};

// The workload of `trace` for simulating its variant with sorted list `queue` ("" = the
// trace's). Null (and `why`) when the trace cannot be simulated: an unknown variant or
// scheduler, a trace cut short, an optimized trace asked to run naive (its sorted-list
// sections were never recorded), or events that do not follow the protocol.
std::optional<SimWorkload> ExtractWorkload(const Trace& trace, const std::string& queue,
                                           std::string* why);

}  // namespace hrad
