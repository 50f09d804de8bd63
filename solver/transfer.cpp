// The hierarchical transfer: refine an (emitter, receiver) pair with the oracle and gather
// the emitter's unshot radiosity into the receiver; the same for point lights.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "solver/check.h"
#include "solver/hash.h"
#include "solver/kernel.h"
#include "solver/near_cells.h"
#include "solver/quadrature.h"
#include "solver/solver.h"

namespace hrad {
namespace {

constexpr int kMaxPoints = 16;
// Links whose whole transport is below this share of the threshold are quick (see Refine).
constexpr double kQuickShare = 0.1;

// An element rule with the basis evaluated at its nodes, built once per shape and order.
struct RuleTable {
  int n = 0;
  std::array<QuadPoint, kMaxPoints> points{};
  std::array<std::array<double, kMaxBasis>, kMaxPoints> psi{};
};

RuleTable MakeTable(Shape shape, int order) {
  RuleTable t;
  const auto rule = ElementRule(shape, order);
  HRAD_CHECK_LE(static_cast<int>(rule.size()), kMaxPoints);
  t.n = static_cast<int>(rule.size());
  const Basis& basis = Basis::Get(shape, order);
  for (int p = 0; p < t.n; ++p) {
    t.points[p] = rule[p];
    basis.Evaluate(rule[p].s, rule[p].t, t.psi[p].data());
  }
  return t;
}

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

}  // namespace

namespace {

uint64_t HashElement(uint64_t h, const Element& e) {
  uint64_t s, t;
  std::memcpy(&s, &e.s0, sizeof s);
  std::memcpy(&t, &e.t0, sizeof t);
  return SplitMix64(h ^ SplitMix64(s ^ SplitMix64(t ^ (uint64_t{e.level} << 1 | (e.sign < 0)))));
}

double UnitFromBits(uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

}  // namespace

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
  Vec3 xs[kMaxPoints], ys[kMaxPoints];
  double g[kMaxPoints * kMaxPoints];  // unoccluded kernel G(x_p, y_q)
  double gmax = 0;
  // Near field: the inner integral is analytic over the larger element, the outer one runs
  // over the nodes of the smaller (`outer_on_receiver`). For each side, `form[side]` holds
  // the point-to-element form factor from its nodes to the other element, and `form_test`
  // the same at test points between the nodes and the corners: a symmetric configuration
  // gives equal values at symmetric nodes, which no residual at the nodes alone would see.
  // The receiver side is always sampled (how well its basis represents what it receives);
  // the emitter side only when it carries the outer integral.
  static constexpr int kTests = 5;
  bool near = false;
  bool outer_on_receiver = true;
  double form[2][kMaxPoints];
  double form_test[2][kTests];
  double test_psi[2][kTests][kMaxBasis];
  bool tests_sampled = false;
  double fmax = 0;  // largest form factor at any sample, either side
  double side_fmax[2] = {0, 0};
  // Visibility, once cast.
  uint8_t blocked[kMaxPoints * kMaxPoints] = {};
  bool partial = false;
  bool hidden = false;  // every ray of a first look and of a jittered probe blocked
  double visible_fraction = 1;

  PairSamples(const PatchGeometry& gr, Element* r_, const PatchGeometry& ge_, Element* e_)
      : r(r_), e(e_), fr(gr, *r_), fe(ge_, *e_), ge(&ge_) {}
};

// One (emitter, receiver) transfer or one point light's projection onto one receiver.
class TransferKernel {
 public:
  TransferKernel(const Solver& s, int receiver, TransferContext& ctx)
      : s_(s),
        ctx_(ctx),
        receiver_(receiver),
        gr_(s.geometry_[receiver]),
        lr_(s.LayoutOf(gr_.shape)),
        tr_(TableFor(gr_.shape, s.options_.order)),
        rho_(s.reflectance_[receiver]),
        kernel_oracle_(s.options_.oracle == OracleKind::kKernel),
        threshold_(s.threshold_) {}

  // Surface-to-surface: returns true if r's subtree gathered anything.
  bool Refine(int emitter, Element* r, Element* e);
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

  // Near cells across an element's shorter side: finer for higher orders.
  int NearCellsPerSide() const { return s_.options_.order + 1; }
  bool CanSplit(const Element& e, double area) const {
    return area * 0.25 >= s_.min_area_ && e.level + 1 < kMaxLevel && !s_.element_budget_reached();
  }
  void EnsureChildren(Element* e, const PatchGeometry& g, const ElementLayout& l) const {
    if (!e->IsLeaf()) return;
    Subdivide(e, g.shape, l, *ctx_.allocator);
    s_.NoteSubdivision();
    ++ctx_.counters.subdivisions;
  }
  // The emitter side: a lazy copy takes its source's children where the source has them
  // (copy on demand), else creates them by push; only the original's children are mesh.
  void EnsureEmitterChildren(Element* e, const PatchGeometry& g, const ElementLayout& l) const {
    if (!e->IsLeaf()) return;
    if (ctx_.emitter_source == nullptr) return EnsureChildren(e, g, l);
    const Element* source = FindCounterpart(ctx_.emitter_source, g.shape, l, *e);
    if (source != nullptr && !source->IsLeaf()) {
      CopyChildren(e, *source, l, *ctx_.allocator);
      ++ctx_.counters.copied_blocks;
    } else {
      Subdivide(e, g.shape, l, *ctx_.allocator);
      ++ctx_.counters.pushed_blocks;
    }
  }
  // The emitter element has finer detail below it: its own children, or (lazy copy) its
  // source's, which its unshot energy still records.
  bool EmitterExpandable(const PairSamples& ps) const {
    return !ps.e->IsLeaf() || (ctx_.emitter_source != nullptr && EmitterDetail(ps) > 0);
  }
  // Upper bound (W per unit form factor) on the unshot power an emitter element misplaces
  // by shooting its own polynomial instead of its subtree's leaves: the L1 norm of the
  // difference, at most sqrt(A) times its L2 norm, which Parseval gives from unshot_energy.
  double EmitterDetail(const PairSamples& ps) const {
    const double own = SquaredNorm(ps.ue, kChannels * ps.le->count());
    const double missing = ps.e->unshot_energy - own;
    // Below float rounding of the stored energy there is nothing below this element.
    return missing > 1e-5 * own ? MaxComponent(rho_) * std::sqrt(ps.fe.area * missing) : 0.0;
  }
  // Form factors at the nodes; with `tests`, at the test points too.
  void SampleNearField(PairSamples& ps, bool tests) const;
  void CastVisibility(int emitter, PairSamples& ps);
  // Coarse visibility of node k of a side (0 receiver, 1 emitter): the G-weighted share of
  // its sample pairs left clear.
  double NodeVisibility(const PairSamples& ps, int side, int k) const;
  Variation OracleVariation(PairSamples& ps, bool with_visibility) const;
  // Residual of f (sampled at a rule's nodes) after projection onto that rule's basis,
  // largest at any node: what a k-th order basis cannot absorb.
  static double Residual(const RuleTable& t, int count, const double* f, int stride);
  bool Split(int emitter, PairSamples& ps, bool can_r, bool can_e, const Variation& v,
             double err_emitter);
  // Gathers with the given per-node visibility, or (null) its own estimate.
  // `quick`: the link's whole transport is a small share of the threshold; near-field
  // detail of the polynomials is not worth resolving (the mean over each element is used).
  void Gather(int emitter, PairSamples& ps, const double* given_vis = nullptr, bool quick = false);
  void DenseVisibility(int emitter, const PairSamples& ps, double* vis) const;
  // 16 jittered segments between the two elements; true if one is clear.
  bool ProbeVisible(int emitter, const PairSamples& ps) const;
  // The kernel-weighted clear share of 8 jittered segments between the two elements.
  double ClearShare(int emitter, const PairSamples& ps) const;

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

bool TransferKernel::Refine(int emitter, Element* r, Element* e) {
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
  ps.delta = 0;
  for (int c = 0; c < kChannels; ++c) {
    sends |= ps.ue[c * ne] != 0;
    ps.delta = std::max(ps.delta, rho_[c] * std::fabs(ps.ue[c * ne]) * inv_sqrt_ae);
  }
  if (!sends) return false;

  for (int p = 0; p < ps.P; ++p) ps.xs[p] = ps.fr.Point(tr_.points[p].s, tr_.points[p].t);
  for (int q = 0; q < ps.Q; ++q) ps.ys[q] = ps.fe.Point(ps.te->points[q].s, ps.te->points[q].t);
  for (int p = 0; p < ps.P; ++p)
    for (int q = 0; q < ps.Q; ++q) {
      const double k = PointKernel(ps.xs[p], gr_.normal, ps.ys[q], ge.normal, s_.r2_min_);
      ps.g[p * ps.Q + q] = k;
      ps.gmax = std::max(ps.gmax, k);
    }
  const double dist = Length(ps.fr.Centroid(gr_.shape) - ps.fe.Centroid(ge.shape));
  ps.near = dist < ps.fr.diameter + ps.fe.diameter;
  if (ps.near) SampleNearField(ps, false);

  const bool can_r = CanSplit(*r, ps.fr.area), can_e = CanSplit(*e, ps.fe.area);
  // Descending into the emitter's existing children needs no new elements.
  const bool can_refine = can_r || can_e || EmitterExpandable(ps);
  if (ps.gmax == 0 && ps.fmax == 0) {
    // No sample sees the other element: stop unless part of the pair faces and refining
    // can find it.
    if (!can_refine) return false;
    Vec3 cr[4], ce[4];
    const int nr_c = ElementCorners(gr_.shape, ps.fr, cr);
    const int ne_c = ElementCorners(ge.shape, ps.fe, ce);
    bool r_front = false, e_front = false;
    for (int i = 0; i < ne_c; ++i)
      r_front |= Dot(gr_.normal, ce[i] - ps.fr.origin) > s_.plane_tolerance_;
    for (int i = 0; i < nr_c; ++i)
      e_front |= Dot(ge.normal, cr[i] - ps.fe.origin) > s_.plane_tolerance_;
    if (!r_front || !e_front) return false;
    return Split(emitter, ps, can_r, can_e, Variation{1, 1}, 0);
  }

  // The oracle on the unoccluded transport first: a pair it refines anyway needs no rays
  // here (its children cast their own), which keeps rays off every internal level.
  const double scale = ps.delta * ps.fr.area * ps.fe.area;  // W per unit kernel variation
  const double fmax = ps.near ? std::max(ps.fmax, ps.fr.area * ps.gmax) : ps.fr.area * ps.gmax;
  const double err_emitter = EmitterDetail(ps) * std::min(1.0, fmax);
  // A link whose whole transport is a small share of the threshold needs no closer look: no
  // oracle, and for visibility the clear share of a few jittered rays (an unbiased
  // estimate; aligned nodes are not), the same for every node.
  const double whole_transport =
      ps.delta * (ps.near ? std::max(ps.fr.area * ps.side_fmax[0], ps.fe.area * ps.side_fmax[1])
                          : ps.fr.area * ps.fe.area * ps.gmax);
  if (whole_transport + err_emitter <= kQuickShare * threshold_) {
    const double clear = s_.effects_.visibility ? ClearShare(emitter, ps) : 1.0;
    if (clear == 0) return false;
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
  const Variation vu = OracleVariation(ps, false);
  if (scale * vu.Total() + err_emitter > threshold_ && can_refine)
    return Split(emitter, ps, can_r, can_e, vu, err_emitter);

  if (s_.effects_.visibility) CastVisibility(emitter, ps);
  if (ps.hidden) return false;
  // Every node pair blocked: a jittered probe decides between hidden and a shadow the
  // aligned nodes missed.
  if (ps.partial && ps.visible_fraction == 0 && !ProbeVisible(emitter, ps)) return false;
  if (ps.partial) {
    // A shadow boundary between the samples: where it runs is unknown, so the whole
    // unoccluded transport is at stake (the share of the largest kernel value, or form factor
    // per unit area, on each side), besides what varies with visibility at the samples.
    Variation vv = OracleVariation(ps, true);
    const double whole = 0.5 * (ps.near ? ps.fmax / std::min(ps.fr.area, ps.fe.area) : ps.gmax);
    vv.receiver = std::max({vv.receiver, vu.receiver, whole});
    vv.emitter = std::max({vv.emitter, vu.emitter, whole});
    if (scale * vv.Total() + err_emitter > threshold_ && can_refine)
      return Split(emitter, ps, can_r, can_e, vv, err_emitter);
  }
  if (plan_tasks_ != nullptr) {
    plan_tasks_->push_back({r, e});
    return true;
  }
  Gather(emitter, ps);
  return true;
}

void TransferKernel::SampleNearField(PairSamples& ps, bool tests) const {
  ps.outer_on_receiver = ps.fr.area <= ps.fe.area;
  static constexpr double kSquareTests[PairSamples::kTests][2] = {
      {0.1, 0.1}, {0.9, 0.1}, {0.9, 0.9}, {0.1, 0.9}, {0.5, 0.5}};
  static constexpr double kTriangleTests[PairSamples::kTests][2] = {
      {0.08, 0.08}, {0.84, 0.08}, {0.08, 0.84}, {0.45, 0.1}, {0.1, 0.45}};
  for (int side = 0; side < 2; ++side) {  // 0: receiver nodes, 1: emitter nodes
    if (side == 1 && ps.outer_on_receiver) break;
    const PatchGeometry& here = side == 0 ? gr_ : *ps.ge;
    const PatchGeometry& there = side == 0 ? *ps.ge : gr_;
    const ElementFrame& fh = side == 0 ? ps.fr : ps.fe;
    const ElementFrame& ft = side == 0 ? ps.fe : ps.fr;
    const Vec3* nodes = side == 0 ? ps.xs : ps.ys;
    const int n = side == 0 ? ps.P : ps.Q;
    Vec3 corners[4];
    const int nc = ElementCorners(there.shape, ft, corners);
    if (!tests) {
      for (int k = 0; k < n; ++k) {
        ps.form[side][k] = PointPolygonFormFactor(nodes[k], here.normal, corners, nc, there.normal);
        ps.side_fmax[side] = std::max(ps.side_fmax[side], ps.form[side][k]);
      }
      ps.fmax = std::max(ps.fmax, ps.side_fmax[side]);
      continue;
    }
    const Basis& basis = (side == 0 ? lr_ : *ps.le).basis();
    const auto& points = here.shape == Shape::kTriangle ? kTriangleTests : kSquareTests;
    for (int k = 0; k < PairSamples::kTests; ++k) {
      const Vec3 x = fh.Point(points[k][0], points[k][1]);
      ps.form_test[side][k] = PointPolygonFormFactor(x, here.normal, corners, nc, there.normal);
      ps.fmax = std::max(ps.fmax, ps.form_test[side][k]);
      basis.Evaluate(points[k][0], points[k][1], ps.test_psi[side][k]);
    }
  }
  if (tests) ps.tests_sampled = true;
}

void TransferKernel::CastVisibility(int emitter, PairSamples& ps) {
  const int P = ps.P, Q = ps.Q;
  // Near-field pairs count even where the node kernel is zero (the analytic integral can
  // see what a node pair cannot); elsewhere only energy-carrying pairs need a ray.
  auto wanted = [&](int i) { return ps.g[i] != 0 || ps.near; };
  Segment segs[kMaxPoints * kMaxPoints];
  int idx[kMaxPoints * kMaxPoints];
  uint8_t hit[kMaxPoints * kMaxPoints];
  uint8_t cast[kMaxPoints * kMaxPoints] = {};
  int m = 0, nblocked = 0, ncast = 0;
  auto run = [&] {
    s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
    ctx_.counters.rays += m;
    for (int k = 0; k < m; ++k)
      if (hit[k]) ps.blocked[idx[k]] = 1, ++nblocked;
    ncast += m;
    m = 0;
  };
  // First 4 x 4 node pairs spread over both elements (Hanrahan's 16 rays): when every one
  // is clear the pair is taken as fully visible. Only a pair with a blocked ray pays for
  // the rest.
  if (P * Q > 16) {
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const int p = a * (P - 1) / 3, q = b * (Q - 1) / 3;
        const int i = p * Q + q;
        if (cast[i] || !wanted(i)) continue;
        cast[i] = 1;
        segs[m] = {ps.xs[p], ps.ys[q]};
        idx[m++] = i;
      }
    run();
    if (ncast > 0 && nblocked == 0) return;  // fully visible
    // All 16 blocked: a jittered probe tells hidden (nothing more to cast) from a shadow
    // boundary the aligned nodes straddle.
    if (ncast > 0 && nblocked == ncast && !ProbeVisible(emitter, ps)) {
      ps.hidden = true;
      return;
    }
  }
  for (int i = 0; i < P * Q; ++i) {
    if (cast[i] || !wanted(i)) continue;
    segs[m] = {ps.xs[i / Q], ps.ys[i % Q]};
    idx[m++] = i;
  }
  run();
  if (ncast == 0) return;
  // Every sample pair blocked is still only "partly visible": dropping such pairs loses
  // each one's small visible share, a bias that no refinement removes. They are gathered
  // with the jittered visibility estimate, which may well be zero.
  ps.partial = nblocked > 0;
  ps.visible_fraction = static_cast<double>(ncast - nblocked) / ncast;
}

double TransferKernel::NodeVisibility(const PairSamples& ps, int side, int k) const {
  double w = 0, wv = 0;
  if (side == 0) {
    for (int q = 0; q < ps.Q; ++q) {
      const double x = ps.te->points[q].w * ps.g[k * ps.Q + q];
      w += x;
      if (!ps.blocked[k * ps.Q + q]) wv += x;
    }
  } else {
    for (int p = 0; p < ps.P; ++p) {
      const double x = tr_.points[p].w * ps.g[p * ps.Q + k];
      w += x;
      if (!ps.blocked[p * ps.Q + k]) wv += x;
    }
  }
  return w > 0 ? wv / w : ps.visible_fraction;
}

double TransferKernel::Residual(const RuleTable& t, int count, const double* f, int stride) {
  double c[kMaxBasis], worst = 0;
  for (int i = 0; i < count; ++i) {
    c[i] = 0;
    for (int k = 0; k < t.n; ++k) c[i] += t.points[k].w * t.psi[k][i] * f[k * stride];
  }
  for (int k = 0; k < t.n; ++k) {
    double fit = 0;
    for (int i = 0; i < count; ++i) fit += c[i] * t.psi[k][i];
    worst = std::max(worst, std::fabs(f[k * stride] - fit));
  }
  return worst;
}

TransferKernel::Variation TransferKernel::OracleVariation(PairSamples& ps,
                                                          bool with_visibility) const {
  const int P = ps.P, Q = ps.Q, nr = lr_.count(), ne = ps.le->count();
  Variation v;
  if (ps.near && !with_visibility && !ps.tests_sampled) SampleNearField(ps, true);
  if (ps.near) {
    // Per side, the residual of the form factor to the other element across its nodes and
    // test points, in kernel units (per unit area of the other element): on the receiver it
    // measures how well the basis represents what arrives, on the emitter (when it carries
    // the outer integral) the quadrature error. With visibility, nodes only: it is known
    // there only.
    for (int side = 0; side < 2; ++side) {
      if (side == 1 && ps.outer_on_receiver) break;
      const RuleTable& t = side == 0 ? tr_ : *ps.te;
      const int count = side == 0 ? nr : ne;
      const int n = side == 0 ? P : Q;
      const double other_area = side == 0 ? ps.fe.area : ps.fr.area;
      double fv[kMaxPoints], c[kMaxBasis], mean = 0;
      for (int k = 0; k < n; ++k) {
        fv[k] = ps.form[side][k] * (with_visibility ? NodeVisibility(ps, side, k) : 1.0);
        mean += t.points[k].w * fv[k];
      }
      double worst;
      if (!kernel_oracle_) {
        worst = 0.5 * (with_visibility ? ps.fmax : mean);
      } else {
        for (int i = 0; i < count; ++i) {
          c[i] = 0;
          for (int k = 0; k < n; ++k) c[i] += t.points[k].w * t.psi[k][i] * fv[k];
        }
        worst = Residual(t, count, fv, 1);
        if (!with_visibility)
          for (int k = 0; k < PairSamples::kTests; ++k) {
            double fit = 0;
            for (int i = 0; i < count; ++i) fit += c[i] * ps.test_psi[side][k][i];
            worst = std::max(worst, std::fabs(ps.form_test[side][k] - fit));
          }
      }
      (side == 0 ? v.receiver : v.emitter) = worst / other_area;
    }
    if (!kernel_oracle_ && ps.outer_on_receiver) v.emitter = v.receiver;
    return v;
  }
  double gv[kMaxPoints * kMaxPoints];
  for (int i = 0; i < P * Q; ++i) gv[i] = with_visibility && ps.blocked[i] ? 0.0 : ps.g[i];
  if (!kernel_oracle_) {
    // Hanrahan's criterion, the transported power rho F dB A, split by area; with a shadow
    // boundary between the samples, the whole unoccluded transport is uncertain.
    double mean = 0;
    for (int p = 0; p < P; ++p)
      for (int q = 0; q < Q; ++q) mean += tr_.points[p].w * ps.te->points[q].w * gv[p * Q + q];
    v.receiver = v.emitter = 0.5 * (with_visibility ? ps.gmax : mean);
    return v;
  }
  // Kernel variation: the residual of G V after projecting it, along each side, onto that
  // side's basis (the constant at order 1, the linear polynomials at order 2, ...).
  for (int q = 0; q < Q; ++q) v.receiver = std::max(v.receiver, Residual(tr_, nr, gv + q, Q));
  for (int p = 0; p < P; ++p) v.emitter = std::max(v.emitter, Residual(*ps.te, ne, gv + p * Q, 1));
  return v;
}

bool TransferKernel::Split(int emitter, PairSamples& ps, bool can_r, bool can_e, const Variation& v,
                           double err_emitter) {
  // Subdivide the side whose variation dominates; the power oracle (equal shares) splits
  // the larger element, as Hanrahan et al. do. The emitter's own detail is resolved by
  // descending into its existing children.
  Element* r = ps.r;
  Element* e = ps.e;
  const double scale = ps.delta * ps.fr.area * ps.fe.area;
  const bool expandable = EmitterExpandable(ps);
  bool split_receiver;
  if (expandable && err_emitter > scale * v.Total())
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
    for (int c = 0; c < kChildren; ++c) any |= Refine(emitter, lr_.Child(r, c), e);
  } else {
    EnsureEmitterChildren(e, *ps.ge, *ps.le);
    for (int c = 0; c < kChildren; ++c) any |= Refine(emitter, r, ps.le->Child(e, c));
  }
  if (any) r->touched = 1;
  return any;
}

// Projects the incident radiosity H onto the receiver's basis,
// proj[c][i] = integral over r of phi_i(x) H(x) dx, and adds rho * proj to its gather.
void TransferKernel::Gather(int emitter, PairSamples& ps, const double* given_vis, bool quick) {
  ++ctx_.counters.links;
  const PatchGeometry& ge = *ps.ge;
  const ElementLayout& le = *ps.le;
  const RuleTable& te = *ps.te;
  const int P = ps.P, Q = ps.Q, nr = lr_.count(), ne = le.count();
  const double inv_sqrt_ae = 1.0 / std::sqrt(ps.fe.area);
  const double sqrt_ar = std::sqrt(ps.fr.area), inv_sqrt_ar = 1.0 / sqrt_ar;
  double dbq[kMaxPoints][kChannels];  // emitter unshot radiosity at its nodes
  for (int q = 0; q < Q; ++q)
    for (int c = 0; c < kChannels; ++c) {
      double v = 0;
      for (int j = 0; j < ne; ++j) v += te.psi[q][j] * ps.ue[c * ne + j];
      dbq[q][c] = v * inv_sqrt_ae;
    }
  // Visibility per receiver node: 1 when every sample pair is clear, else the
  // kernel-weighted visible share of the emitter seen from the node, from a denser jittered
  // set of rays (point-sampled visibility is what limits accuracy in penumbrae).
  double vis[kMaxPoints];
  if (given_vis != nullptr)
    std::copy(given_vis, given_vis + P, vis);
  else
    std::fill(vis, vis + P, 1.0);
  if (given_vis == nullptr && ps.partial) DenseVisibility(emitter, ps, vis);
  double proj[kChannels][kMaxBasis] = {};
  if (!ps.near) {
    // Far field: product Gauss rule.
    for (int p = 0; p < P; ++p) {
      double hp[kChannels] = {0, 0, 0};
      for (int q = 0; q < Q; ++q) {
        const double wg = te.points[q].w * ps.g[p * Q + q];
        for (int c = 0; c < kChannels; ++c) hp[c] += wg * dbq[q][c];
      }
      const double w = vis[p] * tr_.points[p].w * ps.fe.area * sqrt_ar;  // phi = psi/sqrt(A)
      for (int c = 0; c < kChannels; ++c)
        for (int i = 0; i < nr; ++i) proj[c][i] += w * tr_.psi[p][i] * hp[c];
    }
  } else if (ps.outer_on_receiver) {
    ++ctx_.counters.near_links;
    // H(x_p) = vis times the integral over e of G dB: Lambert's formula, exact for the
    // constant basis; a higher-order dB is summed over near cells of e, each the exact form
    // factor of the cell times the mean of dB over it (a Gauss rule for the remainder is
    // unbounded on elongated touching elements).
    NearCell cells[kMaxNearCells];
    double cell_db[kMaxNearCells][kChannels];
    int ncells = 0;
    if (ne > 1) {
      ncells = MakeNearCells(ge.shape, ps.fe, quick ? 0 : NearCellsPerSide(), cells);
      for (int k = 0; k < ncells; ++k) {
        double psi[kMaxBasis];
        CellBasisMeans(le.basis(), cells[k], psi);
        for (int c = 0; c < kChannels; ++c) {
          double v = 0;
          for (int j = 0; j < ne; ++j) v += psi[j] * ps.ue[c * ne + j];
          cell_db[k][c] = v * inv_sqrt_ae;
        }
      }
    }
    for (int p = 0; p < P; ++p) {
      double hp[kChannels];
      if (ncells <= 1) {  // constant dB over e (order 1), or its mean (a quick link)
        const double* db = ne == 1 ? dbq[0] : cell_db[0];
        for (int c = 0; c < kChannels; ++c) hp[c] = db[c] * ps.form[0][p];
      } else {
        std::fill(hp, hp + kChannels, 0.0);
        for (int k = 0; k < ncells; ++k) {
          const double f =
              PointPolygonFormFactor(ps.xs[p], gr_.normal, cells[k].corners, cells[k].n, ge.normal);
          if (f == 0) continue;
          for (int c = 0; c < kChannels; ++c) hp[c] += f * cell_db[k][c];
        }
      }
      const double w = vis[p] * tr_.points[p].w * sqrt_ar;
      for (int c = 0; c < kChannels; ++c)
        for (int i = 0; i < nr; ++i) proj[c][i] += w * tr_.psi[p][i] * hp[c];
    }
  } else {
    ++ctx_.counters.near_links;
    // By symmetry of G: proj_i = integral over e of dB(y) J_i(y) dy with
    // J_i(y) = vis times the integral over r of G phi_i: Lambert's formula for the constant
    // phi_0, near cells of r for the others (as above).
    NearCell cells[kMaxNearCells];
    double cell_psi[kMaxNearCells][kMaxBasis];
    int ncells = 0;
    if (nr > 1) {
      ncells = MakeNearCells(gr_.shape, ps.fr, quick ? 0 : NearCellsPerSide(), cells);
      for (int k = 0; k < ncells; ++k) CellBasisMeans(lr_.basis(), cells[k], cell_psi[k]);
    }
    for (int q = 0; q < Q; ++q) {
      double wg = 0, wgv = 0, vmean = 0;
      for (int p = 0; p < P; ++p) {
        const double k = tr_.points[p].w * ps.g[p * Q + q];
        wg += k;
        wgv += k * vis[p];
        vmean += tr_.points[p].w * vis[p];
      }
      const double vq = wg > 0 ? wgv / wg : vmean;
      double j[kMaxBasis] = {};
      j[0] = ps.form[1][q] * tr_.psi[0][0];  // psi_0 is constant
      if (ncells == 1)                       // quick: the mean of phi
        for (int i = 1; i < nr; ++i) j[i] = ps.form[1][q] * cell_psi[0][i];
      for (int k = 0; k < ncells && ncells > 1; ++k) {
        const double f =
            PointPolygonFormFactor(ps.ys[q], ge.normal, cells[k].corners, cells[k].n, gr_.normal);
        if (f == 0) continue;
        for (int i = 1; i < nr; ++i) j[i] += f * cell_psi[k][i];
      }
      const double w = te.points[q].w * ps.fe.area * vq * inv_sqrt_ar;
      for (int c = 0; c < kChannels; ++c)
        for (int i = 0; i < nr; ++i) proj[c][i] += w * dbq[q][c] * j[i];
    }
  }
  float* gather = lr_.Gather(ps.r);
  for (int c = 0; c < kChannels; ++c) {
    ctx_.incident[c] += proj[c][0] * sqrt_ar;  // phi_0 = 1 / sqrt(A_r)
    if (rho_[c] == 0) continue;
    for (int i = 0; i < nr; ++i) gather[c * nr + i] += static_cast<float>(rho_[c] * proj[c][i]);
  }
  ps.r->touched = 1;
}

double TransferKernel::ClearShare(int emitter, const PairSamples& ps) const {
  constexpr int kRays = 8;
  const PatchGeometry& ge = *ps.ge;
  uint64_t h = HashElement(HashElement(receiver_ * 0x3bull + emitter, *ps.e), *ps.r);
  Segment segs[kRays];
  double w[kRays];
  int m = 0;
  for (int k = 0; k < kRays; ++k) {
    // Stratified in s on one side and t on the other: 8 strata each way, decorrelated.
    h = SplitMix64(h);
    double s = (k + UnitFromBits(h)) / kRays;
    h = SplitMix64(h);
    double t = UnitFromBits(h);
    if (gr_.shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;
    h = SplitMix64(h);
    double u = UnitFromBits(h);
    h = SplitMix64(h);
    double v = ((k * 5 + 3) % kRays + UnitFromBits(h)) / kRays;
    if (ge.shape == Shape::kTriangle && u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 x = ps.fr.Point(s, t), y = ps.fe.Point(u, v);
    const double g = PointKernel(x, gr_.normal, y, ge.normal, s_.r2_min_);
    if (g > 0) segs[m] = {x, y}, w[m++] = g;
  }
  if (m == 0) return 1.0;  // no facing sample pair: the analytic part decides
  uint8_t hit[kRays];
  s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
  ctx_.counters.rays += m;
  // Kernel-weighted, as the transport is: near a contact the nearest pairs carry it.
  double total = 0, clear = 0;
  for (int k = 0; k < m; ++k) {
    total += w[k];
    if (!hit[k]) clear += w[k];
  }
  return clear == total ? 1.0 : clear / total;
}

bool TransferKernel::ProbeVisible(int emitter, const PairSamples& ps) const {
  constexpr int kGrid = 4;
  const PatchGeometry& ge = *ps.ge;
  uint64_t h = HashElement(HashElement(receiver_ * 0x9dull + emitter, *ps.e), *ps.r);
  auto jittered = [&h](int k, Shape shape, double* s, double* t) {
    h = SplitMix64(h);
    *s = ((k % kGrid) + UnitFromBits(h)) / kGrid;
    h = SplitMix64(h);
    *t = ((k / kGrid) + UnitFromBits(h)) / kGrid;
    if (shape == Shape::kTriangle && *s + *t > 1) *s = 1 - *s, *t = 1 - *t;
  };
  Segment segs[kGrid * kGrid];
  int m = 0;
  for (int k = 0; k < kGrid * kGrid; ++k) {
    double s, t, u, v;
    jittered(k, gr_.shape, &s, &t);
    jittered((k * 7 + 3) % (kGrid * kGrid), ge.shape, &u, &v);  // decorrelated strata
    const Vec3 x = ps.fr.Point(s, t), y = ps.fe.Point(u, v);
    if (Dot(gr_.normal, y - x) > 0 && Dot(ge.normal, x - y) > 0) segs[m++] = {x, y};
  }
  if (m == 0) return false;
  uint8_t hit[kGrid * kGrid];
  s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
  ctx_.counters.rays += m;
  for (int k = 0; k < m; ++k)
    if (!hit[k]) return true;
  return false;
}

void TransferKernel::DenseVisibility(int emitter, const PairSamples& ps, double* vis) const {
  // A 4 x 4 stratified grid, jittered per (receiver node, element pair) by a hash of the
  // elements' positions: deterministic, and never aligned with the receiver's nodes (an
  // aligned grid biases every penumbra by half a sample, at every level of refinement).
  constexpr int kGrid = 4;
  const PatchGeometry& ge = *ps.ge;
  const uint64_t pair_seed = HashElement(HashElement(receiver_ * 0x51ull + emitter, *ps.r), *ps.e);
  for (int p = 0; p < ps.P; ++p) {
    Segment segs[kGrid * kGrid];
    double w[kGrid * kGrid];
    int m = 0;
    uint64_t h = SplitMix64(pair_seed + p);
    for (int k = 0; k < kGrid * kGrid; ++k) {
      h = SplitMix64(h);
      double s = ((k % kGrid) + UnitFromBits(h)) / kGrid;
      h = SplitMix64(h);
      double t = ((k / kGrid) + UnitFromBits(h)) / kGrid;
      if (ge.shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;  // fold: area-preserving
      const Vec3 y = ps.fe.Point(s, t);
      const double gk = PointKernel(ps.xs[p], gr_.normal, y, ge.normal, s_.r2_min_);
      if (gk == 0) continue;
      segs[m] = {ps.xs[p], y};
      w[m++] = gk;
    }
    uint8_t hit[kGrid * kGrid];
    s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
    ctx_.counters.rays += m;
    double wsum = 0, wvis = 0;
    for (int k = 0; k < m; ++k) {
      wsum += w[k];
      if (!hit[k]) wvis += w[k];
    }
    // No dense sample in front of the node: fall back to the coarse samples.
    vis[p] = wsum > 0 ? wvis / wsum : NodeVisibility(ps, 0, p);
  }
}

bool TransferKernel::RefineDirect(const PointLight& light, Element* r) {
  ++ctx_.counters.element_pairs;
  const ElementFrame fr(gr_, *r);
  const int P = tr_.n, nr = lr_.count();
  Vec3 xs[kMaxPoints];
  double g[kMaxPoints];  // cos(theta) / d^2 at the nodes
  double gmax_u = 0;
  for (int p = 0; p < P; ++p) {
    xs[p] = fr.Point(tr_.points[p].s, tr_.points[p].t);
    const Vec3 d = light.position - xs[p];
    const double c = Dot(gr_.normal, d);
    double d2 = Dot(d, d);
    if (d2 < s_.r2_min_) d2 = s_.r2_min_;
    g[p] = c > 0 ? c / (d2 * std::sqrt(d2)) : 0.0;
    gmax_u = std::max(gmax_u, g[p]);
  }
  double scale = 0;  // largest reflected intensity, W/sr (0 for a black receiver: accepted)
  for (int c = 0; c < kChannels; ++c)
    scale = std::max(scale, rho_[c] * light.power[c] / (4 * std::numbers::pi));
  const bool can_split = CanSplit(*r, fr.area);
  if (gmax_u == 0) {
    // The light may still see part of the element (it straddles the light's horizon).
    Vec3 corners[4];
    const int n = ElementCorners(gr_.shape, fr, corners);
    bool any_front = false;
    for (int i = 0; i < n; ++i) any_front |= Dot(gr_.normal, light.position - corners[i]) > 0;
    if (!any_front || !can_split) return false;
  }
  uint8_t blocked[kMaxPoints] = {};
  bool partial = false;
  if (s_.effects_.visibility && gmax_u > 0) {
    Segment segs[kMaxPoints];
    int idx[kMaxPoints], m = 0;
    for (int p = 0; p < P; ++p)
      if (g[p] > 0) segs[m] = {xs[p], light.position}, idx[m++] = p;
    uint8_t hit[kMaxPoints];
    s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, receiver_, hit);
    ctx_.counters.rays += m;
    int nblocked = 0;
    for (int k = 0; k < m; ++k)
      if (hit[k]) blocked[idx[k]] = 1, ++nblocked;
    if (nblocked == m) return false;
    partial = nblocked > 0;
  }
  double gv[kMaxPoints], gmean = 0, gsum_u = 0;
  for (int p = 0; p < P; ++p) {
    gv[p] = blocked[p] ? 0.0 : g[p];
    gmean += tr_.points[p].w * gv[p];
    gsum_u += tr_.points[p].w * g[p];
  }
  double measure;
  if (kernel_oracle_)
    measure = std::max(Residual(tr_, nr, gv, 1), partial ? Residual(tr_, nr, g, 1) : 0.0);
  else
    measure = partial ? gmax_u : gmean;
  const double err = scale * fr.area * measure;
  if ((err > threshold_ || gmax_u == 0) && can_split) {
    EnsureChildren(r, gr_, lr_);
    bool any = false;
    for (int c = 0; c < kChildren; ++c) any |= RefineDirect(light, lr_.Child(r, c));
    if (any) r->touched = 1;
    return any;
  }
  ++ctx_.counters.links;
  // The mean is exact by the element's solid angle (integral of cos/d^2 dA), scaled by the
  // visible fraction; higher moments by quadrature.
  Vec3 corners[4];
  const int n = ElementCorners(gr_.shape, fr, corners);
  const double visible = gsum_u > 0 ? gmean / gsum_u : 0.0;
  const double integral = PolygonSolidAngle(light.position, corners, n) * visible;  // of cos/d^2
  float* gather = lr_.Gather(r);
  const double sqrt_ar = std::sqrt(fr.area);
  for (int c = 0; c < kChannels; ++c) {
    const double intensity = light.power[c] / (4 * std::numbers::pi);
    ctx_.incident[c] += intensity * integral;
    gather[c * nr] += static_cast<float>(rho_[c] * intensity * integral / sqrt_ar);
    for (int i = 1; i < nr; ++i) {
      double v = 0;
      for (int p = 0; p < P; ++p) v += tr_.points[p].w * tr_.psi[p][i] * (blocked[p] ? 0 : g[p]);
      gather[c * nr + i] += static_cast<float>(rho_[c] * intensity * sqrt_ar * v);
    }
  }
  r->touched = 1;
  return true;
}

void Solver::Transfer(int emitter, Element* emitter_root, int receiver, Element* receiver_root,
                      TransferContext& ctx) const {
  HRAD_CHECK(ctx.allocator != nullptr);
  ctx.incident = {0, 0, 0};
  ++ctx.counters.transfers;
  TransferKernel kernel(*this, receiver, ctx);
  if (kernel.Refine(emitter, receiver_root, emitter_root)) receiver_root->touched = 1;
}

std::vector<Solver::ElementPair> Solver::ExpandTransfer(int emitter, Element* emitter_root,
                                                        int receiver, Element* receiver_root,
                                                        TransferContext& ctx, int min_tasks) const {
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
  TransferKernel kernel(*this, receiver, ctx);
  kernel.Refine(emitter, pair.receiver, pair.emitter);
}

void Solver::GatherDirectLight(const PointLight& light, int patch, TransferContext& ctx) {
  ctx.incident = {0, 0, 0};
  TransferKernel kernel(*this, patch, ctx);
  if (kernel.RefineDirect(light, roots_[patch])) roots_[patch]->touched = 1;
}

}  // namespace hrad
