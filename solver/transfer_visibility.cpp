// Visibility of an element pair: the first look that classifies it (clear, hidden or
// partial, with what the rays may have missed), the node pairs the oracle weighs, and the
// jittered estimates a link is gathered with.
#include <algorithm>
#include <cmath>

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

void TransferKernel::ClassifyVisibility(int emitter, PairSamples& ps) {
  ps.sight = Sight::kClear;
  if (!s_.effects_.visibility) return;
  const PatchGeometry& ge = *ps.ge;
  // First look: one ray between each stratum of the receiver and each of the emitter (4 x 4),
  // jittered by a hash of the pair's place: unbiased, so a shadow it misses is a share of
  // the transport bounded in expectation (Refine's MissBound), which aligned nodes are not
  // (a shadow edge between fixed nodes is missed at every level of refinement).
  uint64_t h = HashElement(HashElement(receiver_ * 0x6dull + emitter, *ps.r), *ps.e);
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

double TransferKernel::EmitterWeight(const PairSamples& ps, double s, double t) const {
  const Element* leaf = ps.e;
  const ElementLayout& l = *ps.le;
  const Shape shape = ps.ge->shape;
  if (!ps.e->IsLeaf() || (ctx_.emitter_source != nullptr && EmitterDetailNorm(ps) > 0)) {
    // Patch coordinates of the element's point; its own subtree, or (lazy copy) the source's.
    const double scale = static_cast<double>(ps.e->sign) / static_cast<double>(1ull << ps.e->level);
    const double ps_ = ps.e->s0 + s * scale, pt = ps.e->t0 + t * scale;
    const Element* from = ps.e->IsLeaf() ? ctx_.emitter_source : ps.e;
    leaf = FindLeaf(from, shape, l, ps_, pt);
    PatchToElement(*leaf, ps_, pt, &s, &t);
  } else if (!ps.emitter_varies) {
    return 1.0;  // constant over the element: any positive weight
  }
  double psi[kMaxBasis], db = 0;
  l.basis().Evaluate(s, t, psi);
  const float* u = l.Unshot(leaf);
  const int n = l.count();
  for (int c = 0; c < kChannels; ++c)
    for (int j = 0; j < n; ++j) db += psi[j] * u[c * n + j];
  return std::max(db, 0.0) / std::sqrt(ElementFrame(*ps.ge, *leaf).area);
}

double TransferKernel::ClearShare(int emitter, const PairSamples& ps, int kRays,
                                  uint64_t salt) const {
  HRAD_CHECK_LE(kRays, 16);
  const PatchGeometry& ge = *ps.ge;
  uint64_t h = HashElement(HashElement(receiver_ * salt + emitter, *ps.e), *ps.r);
  Segment segs[16];
  double w[16], gk[16];
  int m = 0;
  // Stratified in s on the receiver and in t on the emitter, the emitter's strata in an
  // order drawn per pair (a Latin hypercube): a fixed order would sample a lattice in those
  // two coordinates, and a shadow whose extent depends on both (an occluder halfway
  // between plates aligned with it) would be sampled with a bias, the same at every link.
  int order[16];
  for (int k = 0; k < kRays; ++k) order[k] = k;
  for (int k = kRays - 1; k > 0; --k) {
    h = SplitMix64(h);
    std::swap(order[k], order[h % (k + 1)]);
  }
  for (int k = 0; k < kRays; ++k) {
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
    if (g > 0) segs[m] = {x, y}, gk[m] = g, w[m++] = g * EmitterWeight(ps, u, v);
  }
  if (m == 0) return 1.0;  // no facing sample pair: the analytic part decides
  uint8_t hit[16];
  s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, emitter, hit);
  ctx_.counters.rays += m;
  // Weighted as the transport is, by the kernel (near a contact the nearest pairs carry it)
  // and by the emitter's unshot radiosity (see DenseVisibility). Where the emitter's
  // polynomial is not positive at any sample (a shadowed part of a wall whose pushed light
  // dips below zero there), the kernel alone weighs: taking that as "all clear" gave a
  // link its whole unoccluded transport though every ray was blocked (a floor triangle into
  // the Cornell tall block's front, +17.5 % on the face in some shooting orders).
  double total = 0, clear = 0, total_g = 0, clear_g = 0;
  for (int k = 0; k < m; ++k) {
    total += w[k], total_g += gk[k];
    if (!hit[k]) clear += w[k], clear_g += gk[k];
  }
  if (!(total > 0)) total = total_g, clear = clear_g;
  return clear == total ? 1.0 : clear / total;
}

void TransferKernel::DenseVisibility(int emitter, const PairSamples& ps, int side,
                                     double* vis) const {
  // From each node of `side` (0: the receiver's, 1: the emitter's), a 4 x 4 stratified grid
  // on the other element, jittered per (node, element pair) by a hash of the elements'
  // positions: deterministic, and never aligned with the nodes (an aligned grid biases every
  // penumbra by half a sample, at every level of refinement). Each sample weighs by the
  // kernel and, seen from the receiver, by the emitter's unshot radiosity there: where the
  // emitter is bright and where it is hidden are not independent (a handle lit on its upper
  // half under a desk top), and an unweighted share misses that by tens of per cent.
  constexpr int kGrid = 4;
  const PatchGeometry& here = side == 0 ? gr_ : *ps.ge;
  const PatchGeometry& there = side == 0 ? *ps.ge : gr_;
  const ElementFrame& ft = side == 0 ? ps.fe : ps.fr;
  const Vec3* nodes = side == 0 ? ps.xs : ps.ys;
  const int n = side == 0 ? ps.P : ps.Q;
  const uint64_t pair_seed =
      HashElement(HashElement(receiver_ * (side == 0 ? 0x51ull : 0x77ull) + emitter, *ps.r), *ps.e);
  for (int p = 0; p < n; ++p) {
    Segment segs[kGrid * kGrid];
    double w[kGrid * kGrid];
    int m = 0;
    uint64_t h = SplitMix64(pair_seed + p);
    for (int k = 0; k < kGrid * kGrid; ++k) {
      h = SplitMix64(h);
      double s = ((k % kGrid) + UnitFromBits(h)) / kGrid;
      h = SplitMix64(h);
      double t = ((k / kGrid) + UnitFromBits(h)) / kGrid;
      if (there.shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;  // fold: area-preserving
      const Vec3 y = ft.Point(s, t);
      double gk = PointKernel(nodes[p], here.normal, y, there.normal, s_.r2_min_);
      if (gk == 0) continue;
      if (side == 0) {
        gk *= EmitterWeight(ps, s, t);
        if (gk == 0) continue;
      }
      segs[m] = {nodes[p], y};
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
