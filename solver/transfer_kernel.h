// Private to the transfer's translation units: the samples of one element pair and the
// kernel that refines, classifies visibility for and gathers one (emitter, receiver) transfer
// or one point light's projection. Split by concept over transfer.cpp (refinement),
// transfer_oracle.cpp, transfer_visibility.cpp, transfer_gather.cpp and direct_light.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "solver/hash.h"
#include "solver/quadrature.h"
#include "solver/solver.h"

namespace hrad {

inline constexpr int kMaxPoints = 16;
// The most rays one clear-share estimate casts (TransferKernel::ClearShare).
inline constexpr int kMaxClearRays = 256;

// An element rule with the basis evaluated at its nodes, built once per shape and order.
struct RuleTable {
  int n = 0;
  std::array<QuadPoint, kMaxPoints> points{};
  std::array<std::array<double, kMaxBasis>, kMaxPoints> psi{};
};
const RuleTable& TableFor(Shape shape, int order);

// The element's corners, counter-clockwise; returns 3 or 4.
int ElementCorners(Shape shape, const ElementFrame& f, Vec3* c);

// A sub-domain of an element's reference domain: point = o + u a + v b for (u, v) in the
// reference square or triangle; `share` of the reference measure.
struct QuadCell {
  double o[2], a[2], b[2];
  double share;
};
// The four children of a cell, like the element's own (quadrants, or three corner triangles
// and the rotated middle one).
void ChildCells(Shape shape, const QuadCell& c, QuadCell* kids);

// A hash of an element's place in its patch, for deterministic jitter.
inline uint64_t HashElement(uint64_t h, const Element& e) {
  uint64_t s, t;
  std::memcpy(&s, &e.s0, sizeof s);
  std::memcpy(&t, &e.t0, sizeof t);
  return SplitMix64(h ^ SplitMix64(s ^ SplitMix64(t ^ (uint64_t{e.level} << 1 | (e.sign < 0)))));
}
inline double UnitFromBits(uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

// A point uniformly distributed in stratum k (0..3) of the element's reference domain: the
// quadrant of a parallelogram, or the sub-triangle (the children) of a triangle; u, v in [0, 1).
void StratumPoint(Shape shape, int k, double u, double v, double* s, double* t);

// What the rays say about a pair the unoccluded oracle accepted.
enum class Sight : uint8_t {
  kClear,       // nothing to occlude (visibility off in this scene)
  kUnverified,  // every ray of the first look clear: probably visible, a shadow may hide between
  kHidden,      // every ray of the first look blocked: probably hidden, light may slip between
  kPartial,     // some rays blocked, some clear: a shadow boundary crosses the pair
};

// The samples of one (receiver element, emitter element) pair under examination.
struct PairSamples {
  Element* r;
  Element* e;
  ElementFrame fr, fe;
  const PatchGeometry* ge;
  const ElementLayout* le;
  const RuleTable* te;
  int P, Q;
  const float* ue;  // emitter unshot coefficients
  double delta;     // largest reflected share of the emitter's mean unshot radiosity, W/m^2
  bool emitter_varies = false;  // the emitter's unshot radiosity is not constant over it
  Vec3 xs[kMaxPoints], ys[kMaxPoints];
  double g[kMaxPoints * kMaxPoints];  // unoccluded kernel G(x_p, y_q)
  double gmax = 0;
  // Near field: the inner integral is analytic over one element, the outer one runs over
  // the nodes of the other (`outer_on_receiver`). For each side, `form[side]` holds the
  // point-to-element form factor from its nodes to the other element, and `form_test` the
  // same at test points between the nodes and the corners: a symmetric configuration gives
  // equal values at symmetric nodes, which no residual at the nodes alone would see.
  static constexpr int kTests = 5;
  bool near = false;
  // A quick near link that takes a large share of its emitter element's light (next to a
  // shared edge or across a narrow gap): its form factors vary across the outer element so
  // that the node rule's error, of one sign on every such link, adds up over a closed scene.
  bool large_share = false;
  // A far quick link at order 1 on an emitter element with finer detail below it shoots the
  // detail's shape, not only the element's constant. `leafy_db`: the light at the emitter's
  // nodes, the leaves' there shifted by one constant per channel (`leafy_shift`) so that the
  // rule's mean is the element's own light (`leafy_own`): what the pair carries in all stays
  // the element's (a shot's links still sum to what it shoots), and it goes where the
  // emitter's light is. With the constant, the receivers that see the element's bright part
  // most took too little, and those are the finely meshed receivers, where sibling links put
  // most quick links: by one sign on every such link. Visibility (TransferKernel::Refine):
  // the constant takes the kernel's clear share, the detail (leafy_db less leafy_own) its
  // unoccluded transport less what the blocked rays carry of it (`leafy_blocked`, per
  // channel, the rays' mean of the kernel times the detail): unbiased, and linear in the
  // light, so a fixed mesh stays one discrete system in every shooting order.
  bool leafy = false;
  double leafy_db[kMaxPoints][kChannels];
  double leafy_shift[kChannels];
  double leafy_own[kChannels];
  double leafy_blocked[kChannels] = {0, 0, 0};
  bool outer_on_receiver = true;
  bool side_sampled[2] = {false, false};
  double form[2][kMaxPoints];
  double form_test[2][kTests];
  double test_psi[2][kTests][kMaxBasis];
  bool tests_sampled[2] = {false, false};
  double fmax = 0;  // largest form factor at any sample, either side
  double side_fmax[2] = {0, 0};
  // Visibility, once classified.
  Sight sight = Sight::kClear;
  int first_look = 0;  // rays the first look cast (pairs of strata that face each other)
  uint8_t blocked[kMaxPoints * kMaxPoints] = {};  // node pairs, cast for kPartial only
  double visible_fraction = 1;

  PairSamples(const PatchGeometry& gr, Element* r_, const PatchGeometry& ge_, Element* e_)
      : r(r_), e(e_), fr(gr, *r_), fe(ge_, *e_), ge(&ge_) {}
};

// One (emitter, receiver) transfer or one point light's projection onto one receiver.
class TransferKernel {
 public:
  TransferKernel(const Solver& s, int receiver, TransferContext& ctx);

  // Surface-to-surface: returns true if r's subtree gathered anything. `siblings`: how many
  // links onto r the pair's lineage makes, assuming each emitter split makes four (1 at the
  // transfer's root, times 4 at each emitter split, kept at receiver splits).
  bool Refine(int emitter, Element* r, Element* e, double siblings = 1);
  // Plan mode (element-level parallelism): Refine decides but does not recurse or gather;
  // receiver splits go to `expand`, every other pair with work to do to `tasks`.
  void SetPlan(std::vector<Solver::ElementPair>* expand, std::vector<Solver::ElementPair>* tasks) {
    plan_expand_ = expand;
    plan_tasks_ = tasks;
  }
  // Point light to surface.
  bool RefineDirect(const PointLight& light, Element* r);

 private:
  // What the bases cannot represent of the transport's variation, split by side so that
  // refinement subdivides the side that needs it.
  struct Variation {
    double receiver = 0, emitter = 0;
    double Total() const { return receiver + emitter; }
  };
  enum class Side { kChoose, kReceiver, kEmitter };

  // Near cells across an element's shorter side: finer for higher orders.
  int NearCellsPerSide() const { return s_.options_.order + 1; }
  bool CanSplit(const Element& e, double area) const {
    return area * 0.25 >= s_.min_area_ && e.level + 1 < kMaxLevel && !s_.element_budget_reached();
  }
  void EnsureChildren(Element* e, const PatchGeometry& g, const ElementLayout& l) const;
  // The emitter side: a lazy copy takes its source's children where the source has them
  // (copy on demand), else creates them by push. Every solve shoots from a copy (lazy or
  // deep), so these children are scratch: not mesh, not counted by the element budget.
  void EnsureEmitterChildren(Element* e, const PatchGeometry& g, const ElementLayout& l) const;
  // The emitter element has finer detail below it, in its own subtree or (lazy copy) its
  // source's, which its unshot energy records. Not whether the copy has children yet:
  // children pushed by an earlier pair carry only the element's polynomial, and which pairs
  // ran before on a copy depends on the schedule (each element-variant worker has its own).
  bool EmitterExpandable(const PairSamples& ps) const { return EmitterDetailNorm(ps) > 0; }
  // L2 norm of what the emitter element's polynomial misses of its subtree's unshot
  // radiosity (Parseval, from unshot_energy); 0 below float rounding of the stored energy.
  double EmitterDetailNorm(const PairSamples& ps) const;
  // Upper bound (W) on the power the emitter element misplaces by shooting its own
  // polynomial instead of its subtree: the detail is orthogonal to the element's
  // polynomials, so by Cauchy-Schwarz it is at most the detail's norm times the norm of
  // what those polynomials miss of the receiver's form factor seen from the emitter.
  // With visibility, of the form factor times the nodes' visibility (a partial pair).
  double EmitterDetail(PairSamples& ps, bool with_visibility = false);
  // A lower bound on the distance between any point of the receiver element and any point
  // of the emitter element (<= 0 when their bounding spheres meet).
  double LeastDistance(const PairSamples& ps) const {
    return Length(ps.fr.Centroid(gr_.shape) - ps.fe.Centroid(ps.ge->shape)) -
           ps.fr.Radius(gr_.shape) - ps.fe.Radius(ps.ge->shape);
  }
  // Form factors at one side's nodes; with `tests`, at its test points too.
  void SampleNearSide(PairSamples& ps, int side, bool tests) const;
  // First look at visibility (16 stratified, jittered rays), and for a partial pair the node
  // pairs the oracle weighs.
  void ClassifyVisibility(int emitter, PairSamples& ps);
  // Coarse visibility of node k of a side (0 receiver, 1 emitter): the G-weighted share of
  // its sample pairs left clear.
  double NodeVisibility(const PairSamples& ps, int side, int k) const;
  Variation OracleVariation(PairSamples& ps, bool with_visibility) const;
  // Residual of f (sampled at a rule's nodes) after projection onto that rule's basis,
  // largest at any node: what a k-th order basis cannot absorb.
  static double Residual(const RuleTable& t, int count, const double* f, int stride);
  bool Split(int emitter, PairSamples& ps, bool can_r, bool can_e, const Variation& v,
             double err_emitter, double siblings, Side side = Side::kChoose);
  // Gathers with the given per-node visibility, or (null) its own estimate.
  // `quick`: the link's whole transport is a small share of the threshold; near-field
  // detail of the polynomials is not worth resolving (no near cells: on the receiver's nodes
  // the emitter's light as SeenUnshot weighs it, on the emitter's nodes the receiver's mean),
  // but the power of one that takes a large share of its emitter's light still is, to a
  // looser tolerance (PairSamples::large_share).
  void Gather(int emitter, PairSamples& ps, const double* given_vis = nullptr, bool quick = false);
  // The emitter's unshot radiosity as a receiver point sees it, for a quick near link: its
  // values at the emitter's nodes (dbq) weighted by the rule's weights times the kernel from
  // the point to each node (g), so bounded by them and exact for a constant emitter. Where no
  // node is seen, the emitter's mean.
  void SeenUnshot(const PairSamples& ps, const double* g, const double (*dbq)[kChannels],
                  double* db) const;
  // Fills PairSamples::leafy_db, leafy_shift and leafy_own and sets leafy (order 1, the
  // emitter expandable).
  void LeafyLight(PairSamples& ps) const;
  // What RefineNearPower integrates, and how finely.
  struct NearPower {
    bool on_receiver;  // the outer integral over the receiver's domain, else the emitter's
    const float* ue;   // over the emitter: its light, the polynomial's coefficients
    const double (*dbq)[kChannels];  // the same at the emitter's nodes
    const double* db_const;          // over the receiver: the emitter's light, constant over it
    double share;      // tolerance, relative to the node rule's estimate of the power ...
    double tol;        // ... or (> 0) absolute, W
    int max_depth;     // the adaptive rule's deepest level
  };
  // The power moment of a near link (proj[c][0]) by adaptive quadrature of the outer
  // integral over one side, in place of the node rule's; where visibility is uniform over
  // the pair. Returns the absolute tolerance it used (W), 0 where it did nothing.
  double RefineNearPower(const PairSamples& ps, const double* vis, const NearPower& np,
                         double (*proj)[kMaxBasis]) const;
  // Visibility at the nodes of one side (0 receiver, 1 emitter) of a partial pair, from
  // jittered rays to the other element.
  void DenseVisibility(int emitter, const PairSamples& ps, int side, double* vis) const;
  // The emitter's unshot radiosity (W/m^2 per channel, `db`) at element point (s, t): with
  // `below` (EmitterExpandable), from the finest leaf its subtree (or a lazy copy's source)
  // has there, else from the element's own polynomial.
  void EmitterLight(const PairSamples& ps, bool below, double s, double t, double* db) const;
  // The same summed over channels (>= 0): what a ray sampled there carries.
  double EmitterWeight(const PairSamples& ps, double s, double t) const;
  // The kernel-weighted clear share of `rays` (at most kMaxClearRays) jittered segments
  // between the two elements; `salt` makes independent sets. The share is the clear rays'
  // weight (the kernel times the emitter's light) over all the rays' (a ratio, biased by
  // O(1 / rays)), or with `Share::kBlocked` one less the blocked rays' mean kernel over the
  // node rule's (unbiased; the quick links' at order 1, whose errors only matter summed), or
  // with `Share::kCorrected` the ratio less the bias the kernel-weighted ratio of the same
  // rays shows against that unbiased share (the quick links' at orders 2 and 3).
  enum class Share { kRatio, kBlocked, kCorrected };
  // With `blocked_detail` (kChannels) and PairSamples::leafy, also the mean over the rays of
  // the kernel times the leaves' detail, the blocked rays' only (PairSamples::leafy_blocked).
  double ClearShare(int emitter, const PairSamples& ps, int rays, uint64_t salt,
                    Share share = Share::kRatio, double* blocked_detail = nullptr) const;
  // The node rule's mean of the kernel over the pair: what the rays' mean kernel estimates.
  double RuleKernel(const PairSamples& ps) const;
  // What the jittered estimates' hashes take of the emitter's shot: draw k at the emitter's
  // k-th shot (k from 0) with fresh draws (SolveOptions::fresh_visibility), draw 0 at every
  // shot with frozen ones. Draw 0 adds nothing to the hash, so an emitter's first shot casts
  // the same rays either way, and a scene whose emitters shoot once gets the same answer.
  // The solve's visibility seed (SolveOptions::visibility_seed) is in it too; seed 0 adds nothing.
  uint64_t ShotDraw(int emitter) const {
    const uint64_t k = s_.options_.fresh_visibility ? s_.shots(emitter) : 0;
    return (k == 0 ? 0 : SplitMix64(k)) ^ SeedDraw(s_.options_.visibility_seed);
  }

  const Solver& s_;
  TransferContext& ctx_;
  int receiver_;
  const PatchGeometry& gr_;
  const ElementLayout& lr_;
  const RuleTable& tr_;
  const Rgb rho_;
  const bool kernel_oracle_;
  const double threshold_;
  std::vector<Solver::ElementPair>* plan_expand_ = nullptr;
  std::vector<Solver::ElementPair>* plan_tasks_ = nullptr;
};

}  // namespace hrad
