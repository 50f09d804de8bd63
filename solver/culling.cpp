// Receiver culling for one shot: which surfaces the emitter can see.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "solver/check.h"
#include "solver/hash.h"
#include "solver/solver.h"
#include "solver/sync.h"

namespace hrad {
namespace {

double Unit(uint64_t& h) {
  h = SplitMix64(h);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// A point of the patch for stratum k of an n x n grid, jittered by h.
Vec3 Sample(const PatchGeometry& g, int k, int n, uint64_t& h) {
  double s = ((k % n) + Unit(h)) / n, t = ((k / n) + Unit(h)) / n;
  if (g.shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;
  return g.Point(s, t);
}

constexpr int kPointGrid = 4;      // 16 points on the emitter
constexpr int kDirectionGrid = 16;  // 256 cosine-distributed directions from each
// Surfaces that could take this share of a shot are never culled.
constexpr double kCloseShare = 0.01;
// Angular spacing of the rays from one point (256 cosine-distributed directions: about
// 2 pi / 256 sr each), with margin.
constexpr double kDilation = 0.1;

}  // namespace

void Solver::ShotReceivers(int emitter, const Element* /*emitter_root*/, int64_t shot,
                           TransferContext& ctx, std::vector<int>& receivers) const {
  if (!MakeCullingRays(emitter, shot, ctx)) {
    const PhaseScope phase(Phase::kReceivers);
    receivers.clear();
    for (int r = 0; r < patch_count(); ++r)
      if (CanTransfer(emitter, r)) receivers.push_back(r);
    return;
  }
  TraceCullingRays(emitter, ctx, 0, ctx.cull_rays.size(), ctx);
  CollectShotReceivers(emitter, ctx, receivers);
}

bool Solver::MakeCullingRays(int emitter, int64_t shot, TransferContext& ctx) const {
  if (!(options_.cull && effects_.visibility)) return false;
  const PhaseScope phase(Phase::kReceivers);
  const int n = patch_count();
  const PatchGeometry& ge = geometry_[emitter];
  if (ctx.seen_stamp.size() != static_cast<size_t>(n)) {
    ctx.seen_stamp.assign(n, 0);
    ctx.near_stamp.assign(n, 0);
  }
  if (++ctx.seen_epoch == 0) {  // wrapped: start afresh
    std::fill(ctx.seen_stamp.begin(), ctx.seen_stamp.end(), 0);
    std::fill(ctx.near_stamp.begin(), ctx.near_stamp.end(), 0);
    ctx.seen_epoch = 1;
  }
  // What the emitter sees: rays from stratified points, cosine-distributed (a surface of
  // form factor F is met by a share F of them when nothing hides it).
  const Vec3 nz = ge.normal;
  const Vec3 nx = Normalize(ge.edge_u);
  const Vec3 ny = Cross(nz, nx);
  uint64_t h = SplitMix64(static_cast<uint64_t>(emitter) * 0x9e37ull + static_cast<uint64_t>(shot)) ^
               SeedDraw(options_.visibility_seed);
  std::vector<Segment>& rays = ctx.cull_rays;
  rays.clear();
  rays.reserve(kPointGrid * kPointGrid * kDirectionGrid * kDirectionGrid);
  const double lift = 1e-7 * ge.diameter;
  // Stratified cosine-distributed directions in a local frame, jittered once per solve; each
  // point turns the whole set by its own random angle about the normal.
  static const std::vector<std::array<double, 3>> directions = [] {
    std::vector<std::array<double, 3>> d;
    uint64_t hd = 12345;
    for (int k = 0; k < kDirectionGrid * kDirectionGrid; ++k) {
      const double u1 = ((k % kDirectionGrid) + Unit(hd)) / kDirectionGrid;
      const double u2 = ((k / kDirectionGrid) + Unit(hd)) / kDirectionGrid;
      const double rr = std::sqrt(u1), phi = 2 * std::numbers::pi * u2;
      d.push_back({rr * std::cos(phi), rr * std::sin(phi), std::sqrt(1 - u1)});
    }
    return d;
  }();
  for (int p = 0; p < kPointGrid * kPointGrid; ++p) {
    const Vec3 o = Sample(ge, p, kPointGrid, h) + nz * lift;
    const double turn = 2 * std::numbers::pi * Unit(h);
    const double c = std::cos(turn), s = std::sin(turn);
    const Vec3 ax = nx * c + ny * s, ay = ny * c - nx * s;
    for (const auto& d : directions) rays.push_back({o, ax * d[0] + ay * d[1] + nz * d[2]});
  }
  ctx.cull_hits.resize(rays.size());
  ctx.cull_distance.resize(rays.size());
  return true;
}

void Solver::TraceCullingRays(int emitter, TransferContext& ctx, size_t begin, size_t end,
                              TransferContext& tracer) const {
  const PhaseScope phase(Phase::kReceivers);
  HRAD_CHECK_LE(end, ctx.cull_rays.size());
  if (begin >= end) return;
  visibility_->FirstPatches(std::span<const Segment>(ctx.cull_rays.data() + begin, end - begin), emitter,
                            ctx.cull_hits.data() + begin, ctx.cull_distance.data() + begin);
  tracer.counters.cull_rays += static_cast<int64_t>(end - begin);
}

void Solver::CollectShotReceivers(int emitter, TransferContext& ctx, std::vector<int>& receivers) const {
  const PhaseScope phase(Phase::kReceivers);
  receivers.clear();
  const int n = patch_count();
  const PatchGeometry& ge = geometry_[emitter];
  const std::vector<Segment>& rays = ctx.cull_rays;
  const std::vector<int>& hits = ctx.cull_hits;
  const std::vector<float>& distance = ctx.cull_distance;

  // Candidates: what the rays met, and whatever is close enough that even unseen its
  // transport could exceed the threshold: rho dP A / (pi d^2) > threshold needs the gap d
  // between bounding spheres below this radius.
  std::vector<int>& cand = ctx.candidates;
  cand.clear();
  for (int hit : hits)
    if (hit >= 0 && ctx.near_stamp[hit] != ctx.seen_epoch) {
      ctx.near_stamp[hit] = ctx.seen_epoch;
      cand.push_back(hit);
    }
  // Whatever lies near a point the rays met may be visible although no ray met it (it falls
  // between the rays: small things, or things seen through a gap): within the rays' spacing
  // at that distance of a hit, a surface is a candidate, to be probed.
  // Each surface a ray met is looked around once, as far as its farthest hit's spacing. A
  // surface wholly behind the plane of the one met (the far side of a wall, what is under
  // a floor) is not a candidate.
  const double tolerance = 1e-6 * ge.diameter;
  std::vector<int>& met = ctx.met;  // the distinct surfaces the rays met
  met.clear();
  if (ctx.met_spacing.size() != static_cast<size_t>(n)) ctx.met_spacing.assign(n, 0.0f);
  for (size_t k = 0; k < rays.size(); ++k) {
    const int hit = hits[k];
    if (hit < 0) continue;
    const float spacing = static_cast<float>(kDilation * distance[k]);
    if (ctx.seen_stamp[hit] != ctx.seen_epoch) {
      ctx.seen_stamp[hit] = ctx.seen_epoch;
      ctx.met_spacing[hit] = spacing;
      met.push_back(hit);
    } else {
      ctx.met_spacing[hit] = std::max(ctx.met_spacing[hit], spacing);
    }
  }
  const Vec3 from = ge.Point(ge.shape == Shape::kTriangle ? 1.0 / 3 : 0.5,
                             ge.shape == Shape::kTriangle ? 1.0 / 3 : 0.5);
  for (const int h_id : met) {
    const PatchGeometry& hit = geometry_[h_id];
    const double side = Dot(hit.normal, from - hit.origin) >= 0 ? 1.0 : -1.0;
    grid_.Query(centre_[h_id], radius_[h_id] + ctx.met_spacing[h_id] + tolerance, cand,
                ctx.near_stamp, ctx.seen_epoch, [&](int r) {
                  const double d = side * Dot(hit.normal, centre_[r] - hit.origin);
                  return d > -radius_[r] - plane_tolerance_;
                });
  }
  // Close surfaces stay even unseen: those that could take more than kCloseShare of the
  // shot (form factor up to A_r / (pi d^2) for the gap d between bounding spheres). A patch
  // of area A_r can only be that close within sqrt(A_r / (pi kCloseShare)) + r_r + r_e of
  // the emitter's centre, so each area class is searched as far as its largest reaches.
  for (const AreaClass& c : area_classes_) {
    const double reach = std::sqrt(c.max_area / (std::numbers::pi * kCloseShare));
    c.grid.Query(centre_[emitter], reach + c.max_radius + radius_[emitter], cand, ctx.near_stamp,
                 ctx.seen_epoch, [&](int r) {
                   const double gap = Length(centre_[r] - centre_[emitter]) - radius_[r] - radius_[emitter];
                   return gap <= 0 || geometry_[r].area / (std::numbers::pi * gap * gap) >= kCloseShare;
                 });
  }
  std::sort(cand.begin(), cand.end());  // patch order: deterministic, like the full loop
  ctx.counters.culled += n - static_cast<int64_t>(cand.size());
  for (int r : cand)
    if (CanTransfer(emitter, r)) receivers.push_back(r);
}

}  // namespace hrad
