// Visibility of an element pair: the first look that classifies it (clear, hidden or
// partial, with what the rays may have missed), the node pairs the oracle weighs, and the
// jittered estimates a link is gathered with.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "solver/check.h"
#include "solver/kernel.h"
#include "solver/transfer_kernel.h"

namespace hrad {

void StratumPoint(Shape shape, int k, double u, double v, double* s, double* t) {
  if (shape != Shape::kTriangle) {
    *s = ((k & 1) + u) * 0.5;
    *t = ((k >> 1) + v) * 0.5;
    return;
  }
  // The four children of the reference triangle (0,0), (1,0), (0,1): three in the corners,
  // the middle one rotated. Uniform in the child by folding the unit square.
  static constexpr double kCorner[4][2] = {{0, 0}, {0.5, 0}, {0, 0.5}, {0.5, 0.5}};
  if (u + v > 1) u = 1 - u, v = 1 - v;
  const double sign = k == 3 ? -0.5 : 0.5;
  *s = kCorner[k][0] + sign * u;
  *t = kCorner[k][1] + sign * v;
}

namespace {

// The cells of an element's quadrature nodes: a partition of the reference domain, each
// cell holding its node, from which DenseVisibility casts a node's rays. A parallelogram's
// product rule has cells as wide as the 1D weights (so a cell's measure is its node's
// weight); a triangle's rule is not a product, so its cells are the 64 children of the
// third level, each given to the nearest node (a cell's measure then differs from its
// node's weight by up to a third, which matters only where visibility differs between
// cells, and there far less than the node's point value does).
struct NodeCells {
  Shape shape = Shape::kParallelogram;
  int n1 = 0;                          // parallelogram: nodes per side
  double edge[kMaxPoints + 1] = {};    // parallelogram: the 1D cells' bounds
  std::vector<QuadCell> pieces[kMaxPoints];  // triangle: the children given to each node

  // A point of node p's cell from (u, v), uniform in [0, 1)^2 (a triangle's child picked
  // by the bits `pick`): uniform over the cell.
  void Sample(int p, double u, double v, uint64_t pick, double* s, double* t) const {
    if (shape != Shape::kTriangle) {
      const int i = p / n1, j = p % n1;
      *s = edge[i] + (edge[i + 1] - edge[i]) * u;
      *t = edge[j] + (edge[j + 1] - edge[j]) * v;
      return;
    }
    const auto& c = pieces[p][pick % pieces[p].size()];
    if (u + v > 1) u = 1 - u, v = 1 - v;
    *s = c.o[0] + u * c.a[0] + v * c.b[0];
    *t = c.o[1] + u * c.a[1] + v * c.b[1];
  }
};

NodeCells MakeCells(Shape shape, const RuleTable& rt) {
  NodeCells c;
  c.shape = shape;
  if (shape != Shape::kTriangle) {
    while ((c.n1 + 1) * (c.n1 + 1) <= rt.n) ++c.n1;
    HRAD_CHECK_EQ(c.n1 * c.n1, rt.n);
    for (int i = 0; i < c.n1; ++i) {
      double wi = 0;
      for (int j = 0; j < c.n1; ++j) wi += rt.points[i * c.n1 + j].w;
      c.edge[i + 1] = c.edge[i] + wi;
    }
    return c;
  }
  std::vector<QuadCell> level = {{{0, 0}, {1, 0}, {0, 1}, 1.0}}, next;
  for (int l = 0; l < 3; ++l) {
    next.clear();
    for (const QuadCell& p : level) {
      QuadCell kids[kChildren];
      ChildCells(Shape::kTriangle, p, kids);
      next.insert(next.end(), kids, kids + kChildren);
    }
    level.swap(next);
  }
  for (const QuadCell& p : level) {
    const double cs = p.o[0] + (p.a[0] + p.b[0]) / 3, ct = p.o[1] + (p.a[1] + p.b[1]) / 3;
    int best = 0;
    double best_d = 1e300;
    for (int k = 0; k < rt.n; ++k) {
      const double ds = cs - rt.points[k].s, dt = ct - rt.points[k].t;
      if (ds * ds + dt * dt < best_d) best_d = ds * ds + dt * dt, best = k;
    }
    c.pieces[best].push_back(p);
  }
  for (int k = 0; k < rt.n; ++k)
    HRAD_CHECK_MSG(!c.pieces[k].empty(), "a triangle node without a cell");
  return c;
}

// The cells of TableFor(shape, order)'s nodes, built once.
const NodeCells& CellsOf(Shape shape, int order) {
  static const std::array<NodeCells, 3> square = {
      MakeCells(Shape::kParallelogram, TableFor(Shape::kParallelogram, 1)),
      MakeCells(Shape::kParallelogram, TableFor(Shape::kParallelogram, 2)),
      MakeCells(Shape::kParallelogram, TableFor(Shape::kParallelogram, 3))};
  static const std::array<NodeCells, 3> triangle = {
      MakeCells(Shape::kTriangle, TableFor(Shape::kTriangle, 1)),
      MakeCells(Shape::kTriangle, TableFor(Shape::kTriangle, 2)),
      MakeCells(Shape::kTriangle, TableFor(Shape::kTriangle, 3))};
  return shape == Shape::kTriangle ? triangle[order - 1] : square[order - 1];
}

}  // namespace

void TransferKernel::ClassifyVisibility(int emitter, PairSamples& ps) {
  ps.sight = Sight::kClear;
  if (!s_.effects_.visibility) return;
  const PatchGeometry& ge = *ps.ge;
  // First look: one ray between each stratum of the receiver and each of the emitter (4 x 4),
  // jittered by a hash of the pair's place: unbiased, so a shadow it misses is a share of
  // the transport bounded in expectation (Refine's MissBound), which aligned nodes are not
  // (a shadow edge between fixed nodes is missed at every level of refinement).
  uint64_t h = HashElement(
      HashElement((receiver_ * 0x6dull + emitter) ^ SeedDraw(s_.options_.visibility_seed), *ps.r), *ps.e);
  Segment segs[16];
  int m = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      double u[4];
      for (double& x : u) {
        h = SplitMix64(h);
        x = UnitFromBits(h);
      }
      double s, t, su, tv;
      StratumPoint(gr_.shape, a, u[0], u[1], &s, &t);
      StratumPoint(ge.shape, b, u[2], u[3], &su, &tv);
      const Vec3 x = ps.fr.Point(s, t), y = ps.fe.Point(su, tv);
      // A pair of points that do not face each other carries no light.
      if (PointKernel(x, gr_.normal, y, ge.normal, s_.r2_min_) > 0) segs[m++] = {x, y};
    }
  ps.first_look = m;
  if (m == 0) {  // no facing sample: the analytic part carries the pair, unseen by rays
    ps.sight = Sight::kUnverified;
    return;
  }
  uint8_t hit[16];
  s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
  ctx_.counters.rays += m;
  int nblocked = 0;
  for (int k = 0; k < m; ++k) nblocked += hit[k];
  if (nblocked == 0) {
    ps.sight = Sight::kUnverified;
    return;
  }
  if (nblocked == m) {
    ps.sight = Sight::kHidden;
    return;
  }
  // A shadow boundary crosses the pair: the node pairs the oracle weighs with visibility.
  ps.sight = Sight::kPartial;
  const int P = ps.P, Q = ps.Q;
  Segment node_segs[kMaxPoints * kMaxPoints];
  int idx[kMaxPoints * kMaxPoints];
  uint8_t node_hit[kMaxPoints * kMaxPoints];
  int n = 0;
  // Near-field pairs count even where the node kernel is zero (the analytic integral can
  // see what a node pair cannot); elsewhere only energy-carrying pairs need a ray.
  for (int i = 0; i < P * Q; ++i) {
    if (ps.g[i] == 0 && !ps.near) continue;
    node_segs[n] = {ps.xs[i / Q], ps.ys[i % Q]};
    idx[n++] = i;
  }
  if (n == 0) return;
  s_.visibility_->Occluded(std::span<const Segment>(node_segs, n), receiver_, emitter, node_hit);
  ctx_.counters.rays += n;
  int clear = 0;
  for (int k = 0; k < n; ++k) {
    ps.blocked[idx[k]] = node_hit[k];
    clear += !node_hit[k];
  }
  ps.visible_fraction = static_cast<double>(clear) / n;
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

void TransferKernel::EmitterLight(const PairSamples& ps, bool below, double s, double t,
                                  double* db) const {
  const Element* leaf = ps.e;
  const ElementLayout& l = *ps.le;
  const Shape shape = ps.ge->shape;
  if (below) {
    // Patch coordinates of the element's point; its own subtree, or (lazy copy) the source's
    // whole hierarchy: a copy's leaves may not be materialized down to the source's.
    const double scale = static_cast<double>(ps.e->sign) / static_cast<double>(1ull << ps.e->level);
    const double ps_ = ps.e->s0 + s * scale, pt = ps.e->t0 + t * scale;
    const Element* from = ctx_.emitter_source != nullptr ? ctx_.emitter_source : ps.e;
    leaf = FindLeaf(from, shape, l, ps_, pt);
    PatchToElement(*leaf, ps_, pt, &s, &t);
  }
  double psi[kMaxBasis];
  l.basis().Evaluate(s, t, psi);
  const float* u = l.Unshot(leaf);
  const int n = l.count();
  const double inv_sqrt_a = 1.0 / std::sqrt(ElementFrame(*ps.ge, *leaf).area);
  for (int c = 0; c < kChannels; ++c) {
    double v = 0;
    for (int j = 0; j < n; ++j) v += psi[j] * u[c * n + j];
    db[c] = v * inv_sqrt_a;
  }
}

double TransferKernel::EmitterWeight(const PairSamples& ps, double s, double t) const {
  const bool below = EmitterExpandable(ps);
  if (!below && !ps.emitter_varies) return 1.0;  // constant: any positive weight
  double db[kChannels];
  EmitterLight(ps, below, s, t, db);
  double sum = 0;
  for (int c = 0; c < kChannels; ++c) sum += db[c];
  return std::max(sum, 0.0);
}

double TransferKernel::RuleKernel(const PairSamples& ps) const {
  double g = 0;
  for (int q = 0; q < ps.Q; ++q)
    for (int p = 0; p < ps.P; ++p) g += ps.te->points[q].w * tr_.points[p].w * ps.g[p * ps.Q + q];
  return g;
}

double TransferKernel::ClearShare(int emitter, const PairSamples& ps, int kRays, uint64_t salt,
                                  Share share, double* blocked_detail) const {
  HRAD_CHECK(kRays >= 1 && kRays <= kMaxClearRays);
  const PatchGeometry& ge = *ps.ge;
  uint64_t h =
      HashElement(HashElement((receiver_ * salt + emitter) ^ ShotDraw(emitter), *ps.e), *ps.r);
  // Stratified in s on the receiver and in t on the emitter, the emitter's strata in an
  // order drawn per pair (a Latin hypercube): a fixed order would sample a lattice in those
  // two coordinates, and a shadow whose extent depends on both (an occluder halfway
  // between plates aligned with it) would be sampled with a bias, the same at every link.
  int order[kMaxClearRays];
  for (int k = 0; k < kRays; ++k) order[k] = k;
  for (int k = kRays - 1; k > 0; --k) {
    h = SplitMix64(h);
    std::swap(order[k], order[h % (k + 1)]);
  }
  // Weighted as the transport is, by the kernel (near a contact the nearest pairs carry it)
  // and by the emitter's unshot radiosity (see DenseVisibility). Where the emitter's
  // polynomial is not positive at any sample (a shadowed part of a wall whose pushed light
  // dips below zero there), the kernel alone weighs: taking that as "all clear" gave a
  // link its whole unoccluded transport though every ray was blocked (a floor triangle into
  // the Cornell tall block's front, +17.5 % on the face in some shooting orders).
  double total = 0, clear = 0, total_g = 0, clear_g = 0;
  int facing = 0;
  const bool detail = blocked_detail != nullptr && ps.leafy;
  if (blocked_detail != nullptr) std::fill(blocked_detail, blocked_detail + kChannels, 0.0);
  constexpr int kChunk = 16;  // rays cast at once
  for (int k0 = 0; k0 < kRays; k0 += kChunk) {
    Segment segs[kChunk];
    double w[kChunk], gk[kChunk], ld[kChunk][kChannels];
    int m = 0;
    for (int k = k0; k < std::min(kRays, k0 + kChunk); ++k) {
      h = SplitMix64(h);
      double s = (k + UnitFromBits(h)) / kRays;
      h = SplitMix64(h);
      double t = UnitFromBits(h);
      if (gr_.shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;
      h = SplitMix64(h);
      double u = UnitFromBits(h);
      h = SplitMix64(h);
      double v = (order[k] + UnitFromBits(h)) / kRays;
      if (ge.shape == Shape::kTriangle && u + v > 1) u = 1 - u, v = 1 - v;
      const Vec3 x = ps.fr.Point(s, t), y = ps.fe.Point(u, v);
      const double g = PointKernel(x, gr_.normal, y, ge.normal, s_.r2_min_);
      if (!(g > 0)) continue;
      segs[m] = {x, y}, gk[m] = g;
      if (detail) {  // what the leaves' light there adds to the element's own (PairSamples::leafy)
        double light[kChannels], sum = 0;
        EmitterLight(ps, true, u, v, light);
        for (int c = 0; c < kChannels; ++c) {
          ld[m][c] = light[c] + ps.leafy_shift[c] - ps.leafy_own[c];
          sum += light[c];
        }
        w[m++] = g * std::max(sum, 0.0);
      } else {
        w[m++] = g * EmitterWeight(ps, u, v);
      }
    }
    if (m == 0) continue;
    uint8_t hit[kChunk];
    s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
    ctx_.counters.rays += m;
    facing += m;
    for (int k = 0; k < m; ++k) {
      total += w[k], total_g += gk[k];
      if (!hit[k]) clear += w[k], clear_g += gk[k];
      if (detail && hit[k])
        for (int c = 0; c < kChannels; ++c) blocked_detail[c] += gk[k] * ld[k][c] / kRays;
    }
  }
  if (facing == 0) return 1.0;  // no facing sample pair: the analytic part decides
  if (share != Share::kRatio && total_g > 0 && clear_g > 0 && clear_g < total_g) {
    // The ratio's own total is a sample too: E[clear / total] is not the clear share, and
    // next to a contact, where the nearest pairs carry the transport and few rays reach them,
    // it is low on every link (the furnished box of reflectance 0.9 lost 9 % at epsilon 1,
    // 165,644 of its 165,650 links quick; 0.3 % at the default epsilon). Against the node
    // rule's mean kernel the blocked rays' mean kernel is unbiased: its noise only from the
    // blocked rays, and the sum over many links, which is all that matters for links this
    // small, without the bias. All clear or all blocked stay 1 and 0.
    const double rule = RuleKernel(ps);
    if (rule > 0) {
      const double unbiased = 1.0 - (total_g - clear_g) / (kRays * rule);
      // By the kernel alone: for the element's own light, constant over it at order 1 (see
      // the quick links in transfer.cpp).
      if (share == Share::kBlocked) return std::clamp(unbiased, 0.0, 1.0);
      // Where the light varies over the element (orders 2 and 3), weighed by it, which keeps
      // where the emitter is bright and where it is hidden together (see DenseVisibility):
      // the light-weighted ratio, less the bias the same rays' kernel-weighted ratio shows
      // against the unbiased share. The kernel's heavy tail next to a contact biases both
      // ratios alike; the light's variation over the element changes little of it. Where
      // the light is not positive at any ray, the kernel alone weighs (as below): unbiased.
      // Its price: the share depends on the shape of the shot's light, so at orders 2 and 3
      // a fixed mesh is not one discrete system in every shooting order (up to 1.55 % on
      // office-room's fixed mesh; README, "Does the answer depend on the shooting order?").
      const double corrected = total > 0 ? clear / total + unbiased - clear_g / total_g : unbiased;
      return std::clamp(corrected, 0.0, 1.0);
    }
  }
  if (!(total > 0)) total = total_g, clear = clear_g;
  return clear == total ? 1.0 : clear / total;
}

void TransferKernel::DenseVisibility(int emitter, const PairSamples& ps, int side,
                                     double* vis) const {
  // For each node of `side` (0: the receiver's, 1: the emitter's), 16 rays from points of
  // the node's cell (NodeCells) to a 4 x 4 stratified grid on the other element, jittered
  // per (node, element pair) by a hash of the elements' positions: deterministic, and never
  // aligned with the nodes. An aligned grid biases every penumbra by half a sample, at every
  // level of refinement. Rays from the node itself see a shadow narrower than the node
  // spacing whole or not at all, the same way at every link onto the element: the grille of
  // occluded-plates stayed 0.24-0.31 % off at order 1 from epsilon 1e-4 down, and 0.16 % at
  // order 3 and epsilon 1e-6. Each sample weighs by the kernel and by the emitter's unshot
  // radiosity at its emitter end: where the emitter is bright and where it is hidden are not
  // independent (a handle lit on its upper half under a desk top), and an unweighted share
  // misses that by tens of per cent.
  constexpr int kGrid = 4;
  const PatchGeometry& here = side == 0 ? gr_ : *ps.ge;
  const PatchGeometry& there = side == 0 ? *ps.ge : gr_;
  const ElementFrame& fh = side == 0 ? ps.fr : ps.fe;
  const ElementFrame& ft = side == 0 ? ps.fe : ps.fr;
  const NodeCells& cells = CellsOf(here.shape, s_.options_.order);
  const uint64_t pair_seed = HashElement(
      HashElement((receiver_ * (side == 0 ? 0x51ull : 0x77ull) + emitter) ^ ShotDraw(emitter), *ps.r),
      *ps.e);
  const int n = side == 0 ? ps.P : ps.Q;
  for (int p = 0; p < n; ++p) {
    Segment segs[kGrid * kGrid];
    double w[kGrid * kGrid];
    int m = 0;
    uint64_t h = SplitMix64(pair_seed + p);
    for (int k = 0; k < kGrid * kGrid; ++k) {
      double u[4];
      for (double& x : u) {
        h = SplitMix64(h);
        x = UnitFromBits(h);
      }
      double s = ((k % kGrid) + u[0]) / kGrid, t = ((k / kGrid) + u[1]) / kGrid;
      if (there.shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;  // fold: area-preserving
      h = SplitMix64(h);
      double hs, ht;
      cells.Sample(p, u[2], u[3], h, &hs, &ht);
      const Vec3 x = fh.Point(hs, ht), y = ft.Point(s, t);
      double gk = PointKernel(x, here.normal, y, there.normal, s_.r2_min_);
      if (gk == 0) continue;
      gk *= side == 0 ? EmitterWeight(ps, s, t) : EmitterWeight(ps, hs, ht);
      if (gk == 0) continue;
      segs[m] = {x, y};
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
    vis[p] = wsum > 0 ? wvis / wsum : NodeVisibility(ps, side, p);
  }
}

}  // namespace hrad
