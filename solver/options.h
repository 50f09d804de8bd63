// What the user controls about a solve: accuracy, order, stopping rule.
#pragma once

#include <cstdint>
#include <string>

namespace hrad {

enum class OracleKind {
  kKernel,  // spread of G*V over the quadrature pairs (kernel variation)
  kPower,   // transported power rho * F * dB * A (Hanrahan et al.)
};

const char* OracleName(OracleKind kind);
bool ParseOracle(const std::string& name, OracleKind* kind);

// SolveOptions::fresh_visibility by name: "frozen" (false) or "fresh" (true).
const char* VisibilityDrawsName(bool fresh);
bool ParseVisibilityDraws(const std::string& name, bool* fresh);

struct SolveOptions {
  int order = 2;              // basis order k: 1 constant, 2 linear, 3 quadratic
  double epsilon = 1e-3;      // refinement tolerance, relative to the scene's emitted power
  double min_area = 1e-6;     // smallest element, relative to the scene's total area
  double convergence = 0.999; // stop at 1 - unshot / initial unshot
  OracleKind oracle = OracleKind::kKernel;
  bool force_all_effects = false;   // simulate every effect even where it cannot matter
  bool cull = true;  // skip receivers the emitter cannot see (see Solver::ShotReceivers)
  // Receiver detail: a link onto a receiver element that finer links have already
  // subdivided is taken to its children (no new elements, more links) when it would
  // misplace more than this share of what it carries across the element. 0: off (every link
  // stays where the oracle's absolute threshold leaves it). See Refine in transfer.cpp.
  double receiver_detail = 0;
  // Sequential shooting order. 0: the paper's, the surface with the largest unshot power
  // first. Otherwise each shot takes a surface drawn, from this seed, among those with at
  // least half the largest unshot power: another order a scheduler could have chosen, to
  // measure how much the answer depends on the order alone. Read by sequential shooting
  // (RunShooting) only; the parallel variants schedule their own (the CLI rejects both).
  int64_t order_seed = 0;
  // The jittered rays a link's visibility is estimated with (quick links' clear share, partial
  // links' dense rays). false ("frozen"): hashed from the pair's place, the same at every
  // shot of the emitter, so a fixed mesh is one discrete system whatever the shooting order
  // (what the variants' agreement checks rely on), but a link's few-ray error repeats at
  // every shot. true ("fresh"): drawn again at each of the emitter's shots (its shot count
  // in the hash), so those errors average over the shots; the answer then depends on the
  // order through the rays too. README, "Exact answers, hard cases, energy balance".
  bool fresh_visibility = false;
  int64_t max_elements = 50'000'000;  // refinement stops here (reported), memory guard
  int64_t max_shots = 10'000'000;     // shooting iterations guard (reported if hit)

  // Empty if valid, else what is wrong (for the CLI's exit status 2).
  std::string Validate() const;
};

}  // namespace hrad
