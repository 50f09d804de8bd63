// The hierarchical transfer: refine an (emitter, receiver) pair with the oracle until every
// link it keeps is accurate enough, then gather the emitter's unshot radiosity into the
// receiver. The oracle's measures live in transfer_oracle.cpp, visibility in
// transfer_visibility.cpp, the quadrature of a link in transfer_gather.cpp.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "solver/check.h"
#include "solver/kernel.h"
#include "solver/sync.h"
#include "solver/transfer_kernel.h"

namespace hrad {
namespace {

// Links whose whole transport is below this share of the threshold are quick (see Refine).
constexpr double kQuickShare = 0.1;

// The emitter's detail may misplace at most this share of what a link carries (see Refine).
constexpr double kDetailShare = 1e-4;

// A quick near link that takes more than this share of its emitter element's light (at
// some node, either way round) has its power integrated adaptively (PairSamples::large_share).
// Walls sharing an edge take 0.4-0.5 at the nodes next to it: in closed boxes of reflectance
// 0.99 at epsilon 1, 0.1-0.3 give the same balance, 0.4 lets the cube gain 0.19 % (0.2:
// 3e-5) and 0.5 the box 1 x 1 x 3 23 % (as before; 0.2: 1.4 %).
constexpr double kLargeShare = 0.2;
// The same with sibling links (SolveOptions::sibling_share): the links they push onto a
// receiver's children are small and near, most of them quick, each below kLargeShare, and
// next to a shared edge the node rule's error has one sign on every one. At order 2 the
// elongated furnace lost 0.053 % at rho 0.8 and 0.73 % at rho 0.99 with share 0.3 (0.002 and
// 0.04 % without); at 0.05, 0.004 % and none (+0.0003 %). Taken at every setting it costs
// office-room 6.5 % (1.70 -> 1.81 s) for nothing measurable, so only with sibling links.
constexpr double kSiblingLargeShare = 0.05;

// Expected share of a pair's transport lost to a shadow (or light) that all m rays of an
// unbiased first look miss: a blocked share q escapes m independent rays with probability
// (1 - q)^m, so the expected error is at most max_q q (1 - q)^m = (1 / (m + 1)) (m / (m + 1))^m
// of the transport (0.022 at m = 16). Stratified rays only do better.
double MissBound(int m) {
  if (m <= 0) return 1;
  return std::pow(static_cast<double>(m) / (m + 1), m) / (m + 1);
}

// A link the first look saw no shadow boundary on is gathered with fresh rays, as many as
// keep their noise (the standard deviation of the power they let through) below this share
// of the threshold. Unbiased, each such link's error is noise, but a link may carry up to
// 1 / MissBound (45) thresholds, and 16 rays let a visible share q through with a deviation
// of sqrt(q (1 - q) / 16). On occluded-plates at the default epsilon, the links at the edge
// of an umbra that the first look took as hidden (truly 3-8 % visible) carried 1-4
// thresholds each, and over 24 visibility seeds the receiver's error had a deviation of
// 0.2-1.5 % (up to 4.4 % off at order 3). With 0.02 (and kMaxClearRays) it is 0.08-0.39 %,
// at most 0.91 % off, for 15 % more rays on cornell (3 % more time) and 2 % on office-room;
// 0.05 left a seed 1.1 % off (README, "How noisy is an answer?").
constexpr double kGatherNoise = 0.02;

// The rays that hold a gather of `transport` (W, unoccluded) to kGatherNoise of the
// threshold: the visible share's deviation is at most 0.3 / sqrt(n) where the first look's
// 16 rays saw no boundary (q (1 - q) <= 0.09 up to q = 0.1, a share that 16 rays miss with
// probability 0.19). 16 below 0.27 thresholds, kMaxClearRays (256) above 1.07: up to the
// 45 thresholds such a link may carry, its deviation is then at most 0.84 of the threshold.
int GatherRays(double transport, double threshold) {
  const double x = 0.3 * transport / (kGatherNoise * threshold);
  return static_cast<int>(std::clamp(std::ceil(x * x), 16.0, static_cast<double>(kMaxClearRays)));
}

// The pair's unoccluded transport (W reflected) by the rules: the product rule's sum of the
// kernel at the node pairs in the far field; near, the larger side's form factors at its
// nodes. What a visibility estimate's share multiplies.
double RuleTransport(const PairSamples& ps, const RuleTable& tr) {
  if (!ps.near) {
    double sum = 0;
    for (int p = 0; p < ps.P; ++p) {
      double row = 0;
      for (int q = 0; q < ps.Q; ++q) row += ps.te->points[q].w * ps.g[p * ps.Q + q];
      sum += tr.points[p].w * row;
    }
    return ps.delta * ps.fr.area * ps.fe.area * sum;
  }
  double fr = 0, fe = 0;
  for (int p = 0; p < ps.P; ++p) fr += tr.points[p].w * ps.form[0][p];
  for (int q = 0; q < ps.Q; ++q) fe += ps.te->points[q].w * ps.form[1][q];
  return ps.delta * std::max(ps.fr.area * fr, ps.fe.area * fe);
}

// A deliberate slowdown, set only by the regression check's test
// (HRAD_TEST_EXTRA_KERNEL_WORK=N): N more samplings of the kernel at every element pair,
// their values discarded, so the answer and every work counter stay the same and only the
// instruction count grows. 0 (no extra work) when unset.
int TestExtraKernelWork() {
  static const int n = [] {
    const char* v = std::getenv("HRAD_TEST_EXTRA_KERNEL_WORK");
    return v != nullptr ? std::clamp(std::atoi(v), 0, 100) : 0;
  }();
  return n;
}

RuleTable MakeTable(Shape shape, int order) {
  RuleTable t;
  // At least 3 x 3 nodes: with 2 x 2, the constant basis's far-field product rule is 0.1 %
  // low for every pair at the near-field boundary (one sign: the kernel's even derivatives),
  // which adds up to a loss over a closed scene; and the oracle, seeing the kernel at 4
  // points, refines more than it needs (on a furnished floor: 57k elements instead of 31k).
  const auto rule = ElementRule(shape, std::max(order, 2));
  HRAD_CHECK_LE(static_cast<int>(rule.size()), kMaxPoints);
  t.n = static_cast<int>(rule.size());
  const Basis& basis = Basis::Get(shape, order);
  for (int p = 0; p < t.n; ++p) {
    t.points[p] = rule[p];
    basis.Evaluate(rule[p].s, rule[p].t, t.psi[p].data());
  }
  return t;
}

}  // namespace

const RuleTable& TableFor(Shape shape, int order) {
  static const std::array<RuleTable, 3> square = {MakeTable(Shape::kParallelogram, 1),
                                                  MakeTable(Shape::kParallelogram, 2),
                                                  MakeTable(Shape::kParallelogram, 3)};
  static const std::array<RuleTable, 3> triangle = {MakeTable(Shape::kTriangle, 1),
                                                    MakeTable(Shape::kTriangle, 2),
                                                    MakeTable(Shape::kTriangle, 3)};
  return shape == Shape::kTriangle ? triangle[order - 1] : square[order - 1];
}

int ElementCorners(Shape shape, const ElementFrame& f, Vec3* c) {
  c[0] = f.origin;
  c[1] = f.origin + f.u;
  if (shape == Shape::kTriangle) {
    c[2] = f.origin + f.v;
    return 3;
  }
  c[2] = f.origin + f.u + f.v;
  c[3] = f.origin + f.v;
  return 4;
}

TransferKernel::TransferKernel(const Solver& s, int receiver, TransferContext& ctx)
    : s_(s),
      ctx_(ctx),
      receiver_(receiver),
      gr_(s.geometry_[receiver]),
      lr_(s.LayoutOf(gr_.shape)),
      tr_(TableFor(gr_.shape, s.options_.order)),
      rho_(s.reflectance_[receiver]),
      kernel_oracle_(s.options_.oracle == OracleKind::kKernel),
      threshold_(s.threshold_) {}

void TransferKernel::EnsureChildren(Element* e, const PatchGeometry& g,
                                    const ElementLayout& l) const {
  if (!e->IsLeaf()) return;
  Subdivide(e, g.shape, l, *ctx_.allocator);
  s_.NoteSubdivision();
  ++ctx_.counters.subdivisions;
}

void TransferKernel::EnsureEmitterChildren(Element* e, const PatchGeometry& g,
                                           const ElementLayout& l) const {
  if (!e->IsLeaf()) return;
  const Element* source =
      ctx_.emitter_source != nullptr ? FindCounterpart(ctx_.emitter_source, g.shape, l, *e) : nullptr;
  if (source != nullptr && !source->IsLeaf()) {
    CopyChildren(e, *source, l, *ctx_.allocator);
    ++ctx_.counters.copied_blocks;
  } else {
    Subdivide(e, g.shape, l, *ctx_.allocator);
    ++ctx_.counters.pushed_blocks;
  }
}

bool TransferKernel::Refine(int emitter, Element* r, Element* e, double siblings) {
  const PatchGeometry& ge = s_.geometry_[emitter];
  ++ctx_.counters.element_pairs;
  PairSamples ps(gr_, r, ge, e);
  ps.le = &s_.LayoutOf(ge.shape);
  ps.te = &TableFor(ge.shape, s_.options_.order);
  ps.P = tr_.n;
  ps.Q = ps.te->n;
  ps.ue = ps.le->Unshot(e);
  const int ne = ps.le->count();
  // A black receiver (only with effects forced on) has delta 0: it is accepted at once,
  // which leaves the answer unchanged and still accounts for its incident power.
  const double inv_sqrt_ae = 1.0 / std::sqrt(ps.fe.area);
  bool sends = false;
  double mean2 = 0, detail2 = 0;
  ps.delta = 0;
  for (int c = 0; c < kChannels; ++c) {
    sends |= ps.ue[c * ne] != 0;
    ps.delta = std::max(ps.delta, rho_[c] * std::fabs(ps.ue[c * ne]) * inv_sqrt_ae);
    mean2 += static_cast<double>(ps.ue[c * ne]) * ps.ue[c * ne];
    for (int j = 1; j < ne; ++j) detail2 += static_cast<double>(ps.ue[c * ne + j]) * ps.ue[c * ne + j];
  }
  if (!sends) return false;
  // Below float rounding of pushed coefficients the emitter is constant over the element.
  ps.emitter_varies = detail2 > 1e-10 * mean2;

  for (int p = 0; p < ps.P; ++p) ps.xs[p] = ps.fr.Point(tr_.points[p].s, tr_.points[p].t);
  for (int q = 0; q < ps.Q; ++q) ps.ys[q] = ps.fe.Point(ps.te->points[q].s, ps.te->points[q].t);
  for (int p = 0; p < ps.P; ++p)
    for (int q = 0; q < ps.Q; ++q) {
      const double k = PointKernel(ps.xs[p], gr_.normal, ps.ys[q], ge.normal, s_.r2_min_);
      ps.g[p * ps.Q + q] = k;
      ps.gmax = std::max(ps.gmax, k);
    }
  for (int rep = 0; rep < TestExtraKernelWork(); ++rep) {  // the regression check's own test
    double sink = 0;
    for (int p = 0; p < ps.P; ++p)
      for (int q = 0; q < ps.Q; ++q) sink += PointKernel(ps.xs[p], gr_.normal, ps.ys[q], ge.normal, s_.r2_min_);
    asm volatile("" : : "g"(sink) : "memory");
  }
  const double dist = Length(ps.fr.Centroid(gr_.shape) - ps.fe.Centroid(ge.shape));
  ps.near = dist < ps.fr.diameter + ps.fe.diameter;
  if (ps.near) {
    // Both sides' form factors at their nodes: what either side can receive or send bounds
    // the transport, and the receiver's tell how well its basis represents what arrives.
    SampleNearSide(ps, 0, false);
    SampleNearSide(ps, 1, false);
    ps.outer_on_receiver = ps.fr.area <= ps.fe.area;
  }

  const bool can_r = CanSplit(*r, ps.fr.area), can_e = CanSplit(*e, ps.fe.area);
  // Descending into the emitter's existing children needs no new elements.
  const bool expandable = EmitterExpandable(ps);
  const bool can_refine = can_r || can_e || expandable;
  if (ps.gmax == 0 && ps.fmax == 0) {
    // No sample sees the other element: stop unless part of the pair faces and refining
    // can find it.
    if (!can_refine) return false;
    Vec3 cr[4], ce[4];
    const int nr_c = ElementCorners(gr_.shape, ps.fr, cr);
    const int ne_c = ElementCorners(ge.shape, ps.fe, ce);
    // How far each element reaches in front of the other's plane (largest at a corner).
    double h_r = 0, h_e = 0;
    for (int i = 0; i < ne_c; ++i) h_r = std::max(h_r, Dot(gr_.normal, ce[i] - ps.fr.origin));
    for (int i = 0; i < nr_c; ++i) h_e = std::max(h_e, Dot(ge.normal, cr[i] - ps.fe.origin));
    if (h_r <= s_.plane_tolerance_ || h_e <= s_.plane_tolerance_) return false;
    // What the pair can carry at most: for x on r and y on e at distance R >= d, the
    // cosines are at most h / R, so G <= min(1, h_r / d) min(1, h_e / d) / (pi d^2). Below
    // the quick links' share of the threshold, the sliver that faces is not worth finding
    // (descending to the smallest elements to find it was 80 % of all pairs in the SPLASH
    // room).
    const double d = LeastDistance(ps);
    if (d > 0) {
      const double g_bound =
          std::min(1.0, h_r / d) * std::min(1.0, h_e / d) / (std::numbers::pi * d * d);
      if (ps.delta * ps.fr.area * ps.fe.area * g_bound <= kQuickShare * threshold_) return false;
    }
    return Split(emitter, ps, can_r, can_e, Variation{1, 1}, 0, siblings);
  }

  // The oracle on the unoccluded transport first: a pair it refines anyway needs no rays
  // here (its children cast their own), which keeps rays off every internal level.
  const double scale = ps.delta * ps.fr.area * ps.fe.area;  // W per unit kernel variation
  const double err_emitter = expandable ? EmitterDetail(ps) : 0.0;
  const double whole_transport =
      ps.delta * (ps.near ? std::max(ps.fr.area * ps.side_fmax[0], ps.fe.area * ps.side_fmax[1])
                          : ps.fr.area * ps.fe.area * ps.gmax);
  // Receiver detail (SolveOptions::receiver_detail): finer links have subdivided r already.
  // A link kept on r spreads its light evenly over r, while the links from near, bright
  // emitters bring their peaks to r's leaves; the mix puts too much light where r sees
  // little of this emitter (the corners of a furnace: leaves at 8.4-15.7 for an exact 10,
  // order 1, epsilon 1e-3). Each such link misplaces less than the threshold, but one sign
  // adds up over every shot. Taken to r's children when it would misplace more than a share
  // of what it carries: no new elements, more links.
  // Sibling links (SolveOptions::sibling_share): splitting the emitter makes `siblings`
  // links onto r, each misplacing about as much across r, with one sign. Each alone may pass
  // the threshold while together they do not: on an elongated furnace at order 1 the links
  // from the adjacent walls, split down to pieces an eighth of a wall, stayed on whole end
  // faces and spread a quarter of their light evenly (the faces' edges 20 % too bright,
  // their centres 9 % too dark, at every epsilon). Taken to r's children: no new elements.
  Variation vu;  // the unoccluded variation, once computed
  bool have_vu = false;
  const double sibling_share = s_.options_.SiblingShare();
  // Whether r is subdivided: in a lure, whether its receiver's element is, so that a lure
  // takes the links the receiver would (a lure starts as a bare root).
  if ((sibling_share > 0 || s_.options_.receiver_detail > 0) &&
      (!r->IsLeaf() || (ctx_.receiver_source != nullptr &&
                        CounterpartSubdivided(ctx_.receiver_source, gr_.shape, lr_, *r)))) {
    vu = OracleVariation(ps, false);
    have_vu = true;
    const bool siblings_misplace =
        sibling_share > 0 && scale * vu.receiver * siblings > sibling_share * threshold_;
    const bool link_misplaces = s_.options_.receiver_detail > 0 &&
                                scale * vu.receiver > s_.options_.receiver_detail * whole_transport;
    if (siblings_misplace || link_misplaces)
      return Split(emitter, ps, can_r, can_e, vu, err_emitter, siblings, Side::kReceiver);
  }
  // A link whose whole transport is a small share of the threshold needs no closer look: no
  // oracle, and for visibility the clear share of a few jittered rays (aligned nodes would
  // be biased by their alignment), the same for every node.
  if (whole_transport + err_emitter <= kQuickShare * threshold_) {
    // Taking a large share of the emitter's light, its power is integrated adaptively (Gather).
    const double large = s_.options_.SiblingShare() > 0 ? kSiblingLargeShare : kLargeShare;
    ps.large_share =
        ps.near && std::max(ps.fr.area / ps.fe.area * ps.side_fmax[0], ps.side_fmax[1]) > large;
    // At order 1 the element's own light is constant; where it has finer detail below, a far
    // link shoots the detail's shape (PairSamples::leafy). Not a near one: on the receiver's
    // nodes the emitter's nodes weigh the detail by a kernel that peaks between them
    // (SeenUnshot), and the elongated furnace of reflectance 0.99 then lost 1.3 % at order 1
    // with sibling links (+0.0003 % far only).
    const bool order1 = ps.le->count() == 1;
    if (order1 && !ps.near && EmitterExpandable(ps)) LeafyLight(ps);
    // At order 1 the emitter's own light is constant over the element, so the kernel alone
    // weighs the rays and the blocked share is unbiased; the detail below it, where the link
    // shoots that (PairSamples::leafy), loses what the blocked rays carry of it. Weighed by
    // the kernel alone, a wall element half behind a poster hid the same share of its
    // detail from the room as of its area, though the half behind was dark: the room got
    // too little on every such link (coplanar-overlap lost 0.40 % at order 1 with sibling
    // links; with the detail's own blocked share, 0.12 %). Both are linear in the light, so
    // a fixed mesh stays one discrete system in every shooting order. At higher orders the
    // light varies over the element and weighs the rays; the ratio that weighing makes is
    // biased by O(1 / n), one sign next to contacts (the furnished box at epsilon 1 lost
    // 11.0 / 9.3 % at orders 2 / 3, 0.30 / 0.18 % at the default epsilon), so its bias is
    // estimated on the kernel-weighted ratio of the same rays and taken off
    // (Share::kCorrected; 0.000 % then). Tried before and measured: the blocked share
    // weighed by the light moved the fixed-mesh office's small faces 5-10 % with the
    // shooting order; by the kernel alone it lost accuracy on the Cornell box (order 3,
    // epsilon 1e-4, 8 seeds: L1 0.158 -> 0.206 %; corrected: 0.155 %).
    const Share share = order1 ? Share::kBlocked : Share::kCorrected;
    const double clear = s_.effects_.visibility ? ClearShare(emitter, ps, 8, 0x3b, share,
                                                             ps.leafy ? ps.leafy_blocked : nullptr)
                                                : 1.0;
    if (clear == 0) return false;
    if (ps.leafy)  // the detail over the clear share, which Gather applies to all of it
      for (int q = 0; q < ps.Q; ++q)
        for (int c = 0; c < kChannels; ++c)
          ps.leafy_db[q][c] = ps.leafy_own[c] + (ps.leafy_db[q][c] - ps.leafy_own[c]) / clear;
    double vis[kMaxPoints];
    std::fill(vis, vis + ps.P, clear);
    ++ctx_.counters.quick_links;
    if (plan_tasks_ != nullptr) {
      plan_tasks_->push_back({r, e});
      return true;
    }
    Gather(emitter, ps, vis, /*quick=*/true);
    return true;
  }
  // Not quick: a varying emitter's light is integrated over its own nodes. The power is
  // then exact for its polynomial (the inner integral, the form factor of the receiver seen
  // from each node, is analytic); near cells of the emitter would weigh each cell by its
  // mean, which is first-order wrong next to a shared edge. The oracle's emitter-side
  // residual then refines an emitter too large for the receiver it lights.
  if (ps.near && ps.emitter_varies) ps.outer_on_receiver = false;
  // The emitter's detail against what this link carries. The absolute threshold alone lets
  // every link of a shot misplace up to epsilon of the scene's power, and next to a shared
  // edge those errors all have one sign (the form factor varies across the emitter element
  // the same way for every receiver element along the edge): in a closed box of high
  // reflectance they add up to a gain of energy (+17 % in a closed box of reflectance 0.9 at
  // order 1). Shooting from the children instead costs no new elements, only links.
  if (expandable && err_emitter > kDetailShare * whole_transport)
    return Split(emitter, ps, can_r, can_e, Variation{}, err_emitter, siblings, Side::kEmitter);
  if (!have_vu) vu = OracleVariation(ps, false);
  if (scale * vu.Total() + err_emitter > threshold_ && can_refine)
    return Split(emitter, ps, can_r, can_e, vu, err_emitter, siblings);

  ClassifyVisibility(emitter, ps);
  // The share of the whole unoccluded transport (the largest kernel value, or form factor
  // per unit area, on each side) that visibility puts at stake.
  const double whole = 0.5 * (ps.near ? ps.fmax / std::min(ps.fr.area, ps.fe.area) : ps.gmax);
  if (ps.sight == Sight::kUnverified || ps.sight == Sight::kHidden) {
    // The first look saw no boundary, but one may run between its rays: the expected share
    // it would hide is bounded (MissBound), so a link that carries much is refined until
    // that share is below the threshold. Few links carry that much: at most 1 / (MissBound
    // epsilon) per shot.
    const double stake = MissBound(ps.first_look) * whole;
    const Variation vv{std::max(vu.receiver, stake), std::max(vu.emitter, stake)};
    if (scale * vv.Total() + err_emitter > threshold_ && can_refine)
      return Split(emitter, ps, can_r, can_e, vv, err_emitter, siblings);
    // Gathered with fresh rays, not the first look's: a link kept because its rays were all
    // clear would keep every shadow they missed (and one kept as hidden every gap), a bias
    // of one sign that adds up over the many links along a shadow's edge.
    if (plan_tasks_ != nullptr) {
      plan_tasks_->push_back({r, e});
      return true;
    }
    const double clear = ClearShare(emitter, ps, GatherRays(RuleTransport(ps, tr_), threshold_), 0x8f);
    if (clear == 0) return false;
    double vis[kMaxPoints];
    std::fill(vis, vis + ps.P, clear);
    Gather(emitter, ps, vis);
    return true;
  } else if (ps.sight == Sight::kPartial) {
    // The emitter's detail again, with visibility: F alone can be flat across a far emitter
    // element while F V is not (the bright top of a wall seen past a chair, its dark bottom
    // hidden): shot from the polynomial, the south wall of a furnished box got 4.5 % too much.
    if (expandable) {
      const double err_visible = EmitterDetail(ps, /*with_visibility=*/true);
      if (err_visible > kDetailShare * whole_transport)
        return Split(emitter, ps, can_r, can_e, Variation{}, err_visible, siblings, Side::kEmitter);
    }
    // A shadow boundary between the samples: where it runs is unknown, so the whole
    // unoccluded transport is at stake, besides what varies with visibility at the samples.
    Variation vv = OracleVariation(ps, true);
    vv.receiver = std::max({vv.receiver, vu.receiver, whole});
    vv.emitter = std::max({vv.emitter, vu.emitter, whole});
    if (scale * vv.Total() + err_emitter > threshold_ && can_refine)
      return Split(emitter, ps, can_r, can_e, vv, err_emitter, siblings);
  }
  if (plan_tasks_ != nullptr) {
    plan_tasks_->push_back({r, e});
    return true;
  }
  Gather(emitter, ps);
  return true;
}

bool TransferKernel::Split(int emitter, PairSamples& ps, bool can_r, bool can_e, const Variation& v,
                           double err_emitter, double siblings, Side side) {
  // Subdivide the side whose variation dominates; the power oracle (equal shares) splits
  // the larger element, as Hanrahan et al. do. The emitter's own detail is resolved by
  // descending into its existing children.
  Element* r = ps.r;
  Element* e = ps.e;
  const double scale = ps.delta * ps.fr.area * ps.fe.area;
  const bool expandable = EmitterExpandable(ps);
  bool split_receiver;
  if (side != Side::kChoose)
    split_receiver = side == Side::kReceiver;
  else if (expandable && err_emitter > scale * v.Total())
    split_receiver = false;
  else if (!can_r)
    split_receiver = false;
  else if (!can_e && !expandable)
    split_receiver = true;
  else if (v.receiver != v.emitter)
    split_receiver = v.receiver > v.emitter;
  else
    split_receiver = ps.fr.area >= ps.fe.area;
  if (plan_tasks_ != nullptr) {
    if (split_receiver) {
      EnsureChildren(r, gr_, lr_);
      for (int c = 0; c < kChildren; ++c) plan_expand_->push_back({lr_.Child(r, c), e});
      r->touched = 1;
    } else {
      plan_tasks_->push_back({r, e});
    }
    return true;
  }
  bool any = false;
  if (split_receiver) {
    EnsureChildren(r, gr_, lr_);
    for (int c = 0; c < kChildren; ++c) any |= Refine(emitter, lr_.Child(r, c), e, siblings);
  } else {
    EnsureEmitterChildren(e, *ps.ge, *ps.le);
    for (int c = 0; c < kChildren; ++c)
      any |= Refine(emitter, r, ps.le->Child(e, c), siblings * kChildren);
  }
  if (any) r->touched = 1;
  return any;
}

void Solver::Transfer(int emitter, Element* emitter_root, int receiver, Element* receiver_root,
                      TransferContext& ctx) const {
  const PhaseScope phase(Phase::kTransfer);
  const TraceScope trace(TraceKind::kTransfer, emitter, receiver, 0);
  HRAD_CHECK(ctx.allocator != nullptr);
  ctx.incident = {0, 0, 0};
  ++ctx.counters.transfers;
  TransferKernel kernel(*this, receiver, ctx);
  if (kernel.Refine(emitter, receiver_root, emitter_root)) receiver_root->touched = 1;
}

std::vector<Solver::ElementPair> Solver::ExpandTransfer(int emitter, Element* emitter_root,
                                                        int receiver, Element* receiver_root,
                                                        TransferContext& ctx, int min_tasks) const {
  const PhaseScope phase(Phase::kTransfer);
  const TraceScope trace(TraceKind::kTransfer, emitter, receiver, 1);
  HRAD_CHECK(ctx.allocator != nullptr);
  ++ctx.counters.transfers;
  std::vector<ElementPair> frontier = {{receiver_root, emitter_root}}, next, tasks;
  TransferKernel kernel(*this, receiver, ctx);
  // Breadth first, so the pairs left are of similar size.
  while (!frontier.empty() && static_cast<int>(tasks.size() + frontier.size()) < min_tasks) {
    next.clear();
    kernel.SetPlan(&next, &tasks);
    for (const ElementPair& p : frontier) kernel.Refine(emitter, p.receiver, p.emitter);
    frontier.swap(next);
  }
  tasks.insert(tasks.end(), frontier.begin(), frontier.end());
  return tasks;
}

void Solver::RefinePair(int emitter, int receiver, const ElementPair& pair,
                        TransferContext& ctx) const {
  const PhaseScope phase(Phase::kTransfer);
  const TraceScope trace(TraceKind::kTransfer, emitter, receiver, 2);
  TransferKernel kernel(*this, receiver, ctx);
  kernel.Refine(emitter, pair.receiver, pair.emitter);
}

}  // namespace hrad
