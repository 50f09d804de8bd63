// A traced workload replayed on P virtual processors under its variant's protocol
// (sim_workload.h says what is replayed, sim_engine.h how time advances):
//
// - transfer: the paper's task manager (Algorithm 2). One lock over a queue of (emitter,
//   receiver) transfers; a worker that finds fewer queued than P selects the next shot
//   under it (its receivers found outside it when lures are on), queues its transfers,
//   and takes one; the last transfer of a shot finishes its emitter. No barrier between
//   shots. Without lures a transfer into a surface being shot waits in the queue.
// - emitter: one lock over the choice of the next shot; each worker shoots a whole one.
// - element: shots one at a time between barriers: worker 0 chooses the emitter and plans,
//   all trace the culling rays (shared evenly), then all take the shot's transfers from one
//   index, largest expected first (the cost of the last transfer into that receiver); one
//   whose expected cost exceeds a fair share of what the shot has left is split into 4P
//   equal pieces every worker takes first.
//
// In all three, a receiver section whose lock is taken runs into a lure (no wait) when the
// traced run had lures on; otherwise it waits. Sorted-list, allocator and pending-lure
// sections are replayed as traced, so their locks contend as in the run.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "bench/sim_engine.h"
#include "bench/sim_workload.h"

namespace hrad {

struct SimResult {
  int threads = 0;
  uint64_t cycles = 0;  // serial set-up and wrap-up plus the simulated parallel run
  double seconds = 0;
  SimCounts counts;
  int64_t shots = 0, transfers = 0, splits = 0;
  // Shots whose selection waited because their surface was still being shot (or, without
  // lures, owed transfers): the traced order kept where the run would have chosen another.
  int64_t delayed_selections = 0;
};

SimResult Simulate(const SimWorkload& workload, int threads, const SimMachine& machine);

}  // namespace hrad
