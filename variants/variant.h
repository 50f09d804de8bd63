// The variant seam: a variant decides how transfers are scheduled; the core decides what is
// computed. One virtual call per solve, never per element pair.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "solver/allocator.h"
#include "solver/shooting.h"
#include "solver/solver.h"
#include "solver/sync.h"
#include "variants/task_batches.h"

namespace hrad {

enum class ArenaKind { kThread, kGlobal, kSystem, kMimalloc, kJemalloc };
enum class QueueKind { kNaive, kOptimized };

const char* ArenaName(ArenaKind kind);
bool ParseArena(const std::string& name, ArenaKind* kind);
const char* QueueName(QueueKind kind);
bool ParseQueue(const std::string& name, QueueKind* kind);

struct VariantOptions {
  int threads = 1;
  bool lazy_copy = true;  // emitter copies hold the root only and copy lower levels on demand
  bool lures = true;      // transfer into a lure instead of waiting on a locked receiver
  ArenaKind arena = ArenaKind::kThread;
  QueueKind queue = QueueKind::kOptimized;
  std::string scheduler = "paper";  // a name from SchedulerNames()
  // The task manager hands out runs of small transfers sized by measured cost (with lures;
  // variants/task_manager.h); off: one transfer per request, the paper's protocol.
  bool task_batches = true;
  // How many times a visit's own cost a batch's transfers must take (`--batch-grain`).
  double task_batch_grain = kTaskBatchGrain;

  std::string Validate() const;
};

// What the harness does around each worker: pinning, hardware counters, progress.
class Probe {
 public:
  virtual ~Probe() = default;
  virtual void OnWorkerStart(int worker) {}
  virtual void OnWorkerStop(int worker) {}
  virtual void OnProgress(const ShootingProgress& progress) {}
};

struct LureStats {
  int64_t lures = 0;            // transfers gathered into a lure
  int64_t merged_directly = 0;  // merged by the thread that made the lure
  int64_t merged_pending = 0;   // appended to a locked receiver, merged by whoever unlocked it
  int64_t heuristic = 0;        // lures taken because the receiver was likely to emit next
};

struct CopyStats {
  int64_t copies = 0;           // emitter copies made (one per thread and shot)
  int64_t elements_copied = 0;  // element blocks copied from the original
  int64_t elements_pushed = 0;  // element blocks created in a copy by push
};

struct SchedulerStats {
  // Threads the run's runtime says it has: oneTBB's max_concurrency inside its arena (tbb);
  // the workers started, elsewhere. The per-worker task counts show who really ran.
  int runtime_concurrency = 0;
  int64_t deferred = 0;  // transfers held back until their receiver finished shooting (tbb)
};

struct VariantStats {
  SolveStats solve;                     // convergence, shots, summed counters, elements
  std::vector<WorkerCounters> workers;  // per worker: locks by class, idle and busy cycles
  MemoryStats memory;                   // element storage of the run's allocators
  LureStats lures;
  CopyStats copies;
  SchedulerStats scheduler;
  // The run's first and last instants on the TSC (wall_seconds is the same span on the
  // steady clock): with the workers' start and stop, what variants/time_account.h splits.
  uint64_t begin_cycles = 0, end_cycles = 0;
};

class Variant {
 public:
  virtual ~Variant() = default;
  virtual std::string_view Name() const = 0;
  // Runs shooting to core.options().convergence on options.threads threads.
  virtual VariantStats Solve(Solver& core, const VariantOptions& options, Probe& probe) = 0;
};

}  // namespace hrad
