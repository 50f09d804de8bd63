// Progressive shooting, the paper's Algorithm 1: repeatedly shoot the surface with the
// largest unshot power to every surface that can receive from it.
#pragma once

#include <cstdint>
#include <functional>

#include "solver/solver.h"

namespace hrad {

struct SolveStats {
  double wall_seconds = 0;
  double convergence = 0;          // 1 - unshot / initial unshot, at the end
  double initial_unshot = 0;       // W, mean over channels, after direct light
  int64_t shooting_iterations = 0;
  TransferCounters counters;
  int64_t elements = 0;
  int64_t leaves = 0;
  bool stopped_at_max_shots = false;
  bool element_budget_reached = false;
};

struct ShootingProgress {
  int64_t shots = 0;
  double convergence = 0;
  int64_t elements = 0;
  double seconds = 0;
};
using ProgressFn = std::function<void(const ShootingProgress&)>;

// The orders a scheduler may choose without changing the work beyond what reordering
// alone does: the next shot goes to a surface with at least this share of the largest
// unshot power (SolveOptions::order_seed draws among those; the parallel schedulers start
// no shot weaker than this share of one in flight).
inline constexpr double kOrderShare = 0.5;

// Runs Algorithm 1 to options().convergence on the calling thread. `progress`, if set, is
// called about twice a second.
SolveStats RunShooting(Solver& solver, const ProgressFn& progress = {});

}  // namespace hrad
