// `hrad accuracy SCENE --orders … --epsilons … --out DIR`: what accuracy costs in time.
//
// Solves the scene sequentially at every (order, epsilon), repetitions interleaved (every
// point once, then again), and measures each against a reference: the exact answers of an
// analytic built-in, or else a converged solution computed once and cached in
// DIR/reference.json (reused while its settings match). With --visibility-seeds N each
// point is solved again with N - 1 other draws of the rays, untimed: the spread of its error
// over them is the rays' noise. Writes DIR/accuracy.json, which analysis/accuracy.py draws.
#pragma once

#include <string>
#include <vector>

#include "solver/options.h"

namespace hrad {

struct AccuracyArgs {
  std::string scene;
  std::vector<int> orders{1, 2, 3};
  std::vector<double> epsilons{1e-2, 1e-3, 1e-4};
  double convergence = 0.9999;
  double min_area = 1e-6;
  double receiver_detail = 0;  // SolveOptions::receiver_detail of the measured solves
  double sibling_share = SolveOptions::kSiblingShareByOrder;  // the measured solves' (by order)
  std::string visibility_draws = "fresh";  // frozen or fresh: every solve's, the reference's too
  int repetitions = 3;
  // Visibility seeds per point (SolveOptions::visibility_seed 0 .. N - 1): seed 0 is timed and
  // its error reported as the point's; with N > 1 the error's spread over the seeds too.
  int visibility_seeds = 1;
  int reference_order = 3;
  double reference_epsilon = 0;  // 0: a quarter of the smallest epsilon
  int samples_per_side = 4;      // sample points per patch side (converged reference)
  std::string out;
  bool quiet = false;
};

// Throws std::invalid_argument (usage: exit 2) or SceneError for bad arguments or scenes.
int RunAccuracy(const AccuracyArgs& args);

}  // namespace hrad
