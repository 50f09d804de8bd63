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
  // Sibling links: splitting an emitter element makes several links onto one receiver
  // element, and what each misplaces across it has the same sign (the receiver's form
  // factor to each piece varies alike), so they add up where each alone passes the
  // threshold. A link onto a receiver element that finer links have subdivided goes to its
  // children when its misplacement times its siblings' number exceeds this share of the
  // threshold (no new elements, more links). 0: off. kSiblingShareByOrder (the default):
  // 0.3 at order 1, off at orders 2 and 3 (SiblingShare()). At order 1 it makes the answer
  // converge as epsilon falls (the elongated furnace, cornell, office-room) and is ahead on
  // error against time; at orders 2 and 3 it is not ahead everywhere and moves a fixed mesh's
  // small faces with the shooting order (README, "Exact answers, hard cases, energy
  // balance"). With it, quick near links are integrated adaptively from a smaller share of
  // their emitter's light (transfer.cpp), or the links it pushes down lose energy. See
  // Refine in transfer.cpp.
  static constexpr double kSiblingShareByOrder = -1;
  double sibling_share = kSiblingShareByOrder;
  // The sibling share in effect: sibling_share, or by the order where it is
  // kSiblingShareByOrder.
  double SiblingShare() const {
    if (sibling_share != kSiblingShareByOrder) return sibling_share;
    return order == 1 ? 0.3 : 0.0;
  }
  // Sequential shooting order. 0: the paper's, the surface with the largest unshot power
  // first. Otherwise each shot takes a surface drawn, from this seed, among those with at
  // least half the largest unshot power: another order a scheduler could have chosen, to
  // measure how much the answer depends on the order alone. Read by sequential shooting
  // (RunShooting) only; the parallel variants schedule their own (the CLI rejects both).
  int64_t order_seed = 0;
  // Sequential shots taken at once. 1: one at a time. Otherwise each step takes up to this
  // many surfaces, the largest unshot power first and every one with at least kOrderShare of
  // it, and shoots each from a snapshot of its unshot light taken before any of them shoots;
  // light they send one another arrives after all have shot. That is what as many idle
  // workers of a parallel variant do at once, made reproducible: what concurrency alone does
  // to the work and the answer (README, "Does the answer depend on the shooting order?").
  // Read by RunShooting only; the CLI rejects it with a parallel variant or an order seed.
  int order_batch = 1;
  // The jittered rays a link's visibility is estimated with (quick links' clear share, partial
  // links' dense rays). true ("fresh", the default): drawn again at each of the emitter's
  // shots (its shot count in the hash), so a link's few-ray error averages over the shots
  // instead of repeating at every bounce (in a closed bright box frozen draws gained 0.3-0.6 %
  // of the emitted energy at the default epsilon and lost up to 22 % at epsilon 1). The
  // answer then depends on the shooting order through the rays too. false ("frozen"):
  // hashed from the pair's place alone, the same at every shot, so a fixed mesh is one
  // discrete system whatever the shooting order: what the variants' agreement checks hold a
  // parallel run to. README, "Exact answers, hard cases, energy balance".
  bool fresh_visibility = true;
  // Which draw of every jittered ray the solve casts (first looks, gathers, culling). 0: the
  // default draw; another seed gives another, equally likely solution, so solving with a few
  // seeds measures how much of an answer's error is the rays' noise (README, "How noisy is an
  // answer?").
  int64_t visibility_seed = 0;
  int64_t max_elements = 50'000'000;  // refinement stops here (reported), memory guard
  int64_t max_shots = 10'000'000;     // shooting iterations guard (reported if hit)

  // Empty if valid, else what is wrong (for the CLI's exit status 2).
  std::string Validate() const;
};

}  // namespace hrad
