// The scheduler seam: which emitter the parallel variants shoot next, in what order its
// transfers go out, and, at transfer level, how those transfers reach the workers (the
// paper's shared task manager, per-worker deques with stealing, oneTBB). One virtual call
// per shot or per run, never per element pair.
#pragma once

#include <functional>
#include <string_view>
#include <vector>

#include "variants/shared_state.h"

namespace hrad {

class ProgressClock;

// One (emitter, receiver) transfer of one shot.
struct Task {
  int emitter = -1;
  int receiver = -1;
  int64_t shot = -1;
};

// What a transfer-level run hands its scheduler: the shared state, the workers (with their
// counter slots), and the harness's hooks. The scheduler runs the workers until the run is
// over (converged, or out of shots, and nothing left in flight) and returns the shots taken.
struct TransferRun {
  SharedState& state;
  std::vector<Worker>& workers;
  std::vector<WorkerCounters>& counters;
  Probe& probe;
  ProgressClock& clock;
  SchedulerStats& stats;
};

// Runs one transfer on a worker: from the worker's copy of the emitter into the receiver.
void RunTransfer(SharedState& state, Worker& w, const Task& task);

class Scheduler {
 public:
  using Eligible = std::function<bool(int)>;

  // A surface is not shot while one being shot holds more than 1 / kOrderShare times its
  // unshot power: it would go before that light reached it, and be shot again later. The
  // share is the sequential reorderings' (solver/shooting.h), so each choice is one a
  // reordering could make; concurrent shots still miss each other's light, which adds
  // shots where few surfaces shoot at once (variants_test, ExpectSameWork).

  virtual ~Scheduler() = default;
  virtual std::string_view Name() const = 0;
  // Whether it can schedule the variant of that name.
  virtual bool Schedules(std::string_view variant) const = 0;

  // --- The emitter policy, called with the caller's selection lock held. ---
  // The next emitter among the surfaces `eligible` admits, while `shooting` are being shot;
  // -1 to wait for work in flight (or if none is left). Default, the paper's: the largest
  // unshot power, unless it is far weaker than one being shot (nearly sequential order).
  virtual int PickEmitter(SharedState& state, const Eligible& eligible,
                          const std::vector<int>& shooting);
  // After a pick: the surface likely to be shot next, kept free by a lure (the paper's
  // heuristic), or -1. Default: the largest unshot power among the eligible.
  virtual int LikelyNextEmitter(SharedState& state, const Eligible& eligible);
  // The order in which one shot's transfers go out; they arrive in patch order, which the
  // default keeps. May be called from several workers at once (emitter level).
  virtual void OrderReceivers(const Solver& core, int emitter, std::vector<int>& receivers) {}

  // --- Transfer level: runs the workers to the end of the run; returns the shots. ---
  virtual int64_t RunTransfers(TransferRun& run) = 0;
};

}  // namespace hrad
