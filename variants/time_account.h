// Where a run's time went: the paper's cumulated times made exact. Every cycle of P x wall
// (P workers) is charged to one bucket: serial set-up before the first worker starts, each
// worker's start-up lag, its phases (solver/sync.h), its lock waits by class, its idle time
// waiting for tasks, its wait at the final barrier, and serial wrap-up after the last worker
// stops. The buckets are read on the TSC, P x wall on the steady clock; what is left between
// them is reported, never absorbed.
#pragma once

#include <array>
#include <cstdint>

#include "solver/sync.h"
#include "variants/variant.h"

namespace hrad {

struct TimeAccount {
  int threads = 0;
  double wall_seconds = 0;       // steady clock
  double cycles_per_second = 0;  // TSC
  // Cycles summed over the workers (a serial stretch counts P times: the others wait).
  uint64_t setup = 0;    // before the first worker started: initial shot, lists, arenas
  uint64_t startup = 0;  // each worker from the first worker's start to its own
  std::array<uint64_t, kPhases> phases{};
  std::array<uint64_t, kLockClasses> lock_wait{};
  uint64_t idle_task = 0;
  uint64_t final_barrier = 0;
  uint64_t wrap_up = 0;  // after the last worker stopped: lures merged, flush, counts

  uint64_t Accounted() const;
  // P x wall in TSC cycles.
  double ThreadWallCycles() const { return threads * wall_seconds * cycles_per_second; }
  // (P x wall - accounted) / (P x wall): 0 when every cycle is in a bucket.
  double UnaccountedShare() const;
};

// The account of a finished run (its workers' counters and its begin and end instants).
TimeAccount AccountTime(const VariantStats& stats, double cycles_per_second);

}  // namespace hrad
