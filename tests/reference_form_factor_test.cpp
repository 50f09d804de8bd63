// The occluded form-factor reference against Howell's closed forms, Lambert's strip value,
// and a Monte Carlo estimate of its own (ray against polygon, nothing shared with it).
#include "scenes/reference_form_factor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace hrad {
namespace {

ConvexPolygon RectZ(double x0, double x1, double y0, double y1, double z, bool up) {
  if (up) return {{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}}};
  return {{{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}}};
}

// Does the segment x -> y cross the convex polygon (strictly inside)?
bool Crosses(const Vec3& x, const Vec3& y, const ConvexPolygon& poly) {
  const Vec3 n = poly.Normal();
  const double dx = Dot(n, x - poly.v[0]), dy = Dot(n, y - poly.v[0]);
  if ((dx > 0) == (dy > 0) || dx == dy) return false;
  const Vec3 p = x + (y - x) * (dx / (dx - dy));
  for (size_t i = 0; i < poly.v.size(); ++i) {
    const Vec3& a = poly.v[i];
    const Vec3& b = poly.v[(i + 1) % poly.v.size()];
    if (Dot(Cross(b - a, p - a), n) <= 0) return false;
  }
  return true;
}

// F(receiver -> emitter) by uniform points on both unit squares (z = 0 up, z = 1 down):
// mean of G V times the emitter's area, with its standard error.
std::pair<double, double> MonteCarlo(const std::vector<ConvexPolygon>& occluders, int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 x{u(rng), u(rng), 0}, y{u(rng), u(rng), 1};
    const Vec3 d = y - x;
    const double r2 = Dot(d, d);
    double g = d.z * d.z / (std::numbers::pi * r2 * r2);
    for (const ConvexPolygon& o : occluders)
      if (Crosses(x, y, o)) g = 0;
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / n;
  return {mean, std::sqrt((sum2 / n - mean * mean) / n)};
}

const ConvexPolygon kReceiver = RectZ(0, 1, 0, 1, 0, true);
const ConvexPolygon kEmitter = RectZ(0, 1, 0, 1, 1, false);

TEST(ReferenceFormFactor, MatchesHowellWithinItsErrorBar) {
  const ReferenceValue p = ReferenceFormFactor(kReceiver, kEmitter, {});
  EXPECT_NEAR(p.value, FfParallel(1, 1, 1), std::max(p.error, 1e-12));
  EXPECT_LT(p.error, 1e-6);
  const ConvexPolygon wall{{{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 0}}};  // 2 high, faces +y
  const ReferenceValue q = ReferenceFormFactor(kReceiver, wall, {}, 1e-8);
  EXPECT_NEAR(q.value, FfPerpendicular(1, 1, 2), std::max(q.error, 1e-12));
}

TEST(ReferenceFormFactor, StripOccluderMatchesLambertsIntegral) {
  // A strip across the whole pair at mid-height: 0.0817631 by Lambert's formula integrated.
  const ReferenceValue r =
      ReferenceFormFactor(kReceiver, kEmitter, {RectZ(-1, 2, 0.3, 0.7, 0.5, false)});
  EXPECT_NEAR(r.value, 0.0817631, 1e-6);
}

TEST(ReferenceFormFactor, TriangleReceiverCoversHalfTheSquare) {
  // By symmetry each half of the square receiver has the whole square's form factor.
  const ConvexPolygon tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  const ReferenceValue t = ReferenceFormFactor(tri, kEmitter, {});
  EXPECT_NEAR(t.value, FfParallel(1, 1, 1), 1e-6);
}

// The six faces of an axis-aligned box.
std::vector<ConvexPolygon> BoxFaces(double x0, double x1, double y0, double y1, double z0, double z1) {
  return {RectZ(x0, x1, y0, y1, z1, true),
          RectZ(x0, x1, y0, y1, z0, false),
          {{{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}}},
          {{{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}},
          {{{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}},
          {{{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}}}};
}

TEST(ReferenceFormFactor, BoxCastsTheShadowOfItsSilhouette) {
  // Seen from a point above the emitter, a box's shadow is that of its silhouette: the
  // convex hull of its projected corners, here as one polygon just above the emitter. The
  // faces' shadows meet along edges, some on the same side of one (a side's shadow inside
  // the top's): before, both counted that edge and the box took all but 2 % of the light.
  const Vec3 x{0.8, 0.6, 2}, nx{0, 0, -1};
  const ConvexPolygon floor = RectZ(0, 1, 0, 1, 0, true);
  const double x0 = 0.3, x1 = 0.7, y0 = 0.2, y1 = 0.9, z0 = 0.5, z1 = 0.6, h = 0.01;
  struct P {
    double u, v;
  };
  std::vector<P> pts;
  for (double px : {x0, x1})
    for (double py : {y0, y1})
      for (double pz : {z0, z1}) {
        const double t = (x.z - h) / (x.z - pz);
        pts.push_back({x.x + (px - x.x) * t, x.y + (py - x.y) * t});
      }
  std::sort(pts.begin(), pts.end(), [](P a, P b) { return a.u < b.u || (a.u == b.u && a.v < b.v); });
  auto turn = [](P o, P a, P b) { return (a.u - o.u) * (b.v - o.v) - (a.v - o.v) * (b.u - o.u); };
  std::vector<P> hull;  // Andrew's monotone chain
  for (int pass = 0; pass < 2; ++pass) {
    const size_t base = hull.size();
    for (size_t i = 0; i < pts.size(); ++i) {
      const P q = pts[pass == 0 ? i : pts.size() - 1 - i];
      while (hull.size() >= base + 2 && turn(hull[hull.size() - 2], hull.back(), q) <= 0) hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
  }
  ConvexPolygon silhouette;
  for (const P& q : hull) silhouette.v.push_back({q.u, q.v, h});
  const double box = VisibleFormFactor(x, nx, floor, BoxFaces(x0, x1, y0, y1, z0, z1));
  const double top = VisibleFormFactor(x, nx, floor, {RectZ(x0, x1, y0, y1, z1, true)});
  EXPECT_NEAR(box, VisibleFormFactor(x, nx, floor, {silhouette}), 1e-9 * box);
  EXPECT_LT(box, top);  // the side facing x adds to the top's shadow
  EXPECT_GT(box, 0.9 * top);
}

struct OccluderCase {
  const char* name;
  std::vector<ConvexPolygon> occluders;
};

class ReferenceAgainstMonteCarlo : public ::testing::TestWithParam<OccluderCase> {};

TEST_P(ReferenceAgainstMonteCarlo, AgreesWithinFourStandardErrors) {
  const auto& c = GetParam();
  const ReferenceValue r = ReferenceFormFactor(kReceiver, kEmitter, c.occluders);
  const auto [mean, se] = MonteCarlo(c.occluders, 2'000'000);
  EXPECT_NEAR(r.value, mean, 4 * se + r.error) << c.name << ": reference " << r.value << " +- "
                                               << r.error << ", Monte Carlo " << mean << " +- " << se;
  EXPECT_LT(r.value, FfParallel(1, 1, 1));  // an occluder only takes light away
}

ConvexPolygon Tilted() {
  const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
  auto p = [&](double x, double y) { return Vec3{0.5 + x, 0.5 + y * c, 0.5 + y * s}; };
  return {{p(-0.25, -0.25), p(-0.25, 0.25), p(0.25, 0.25), p(0.25, -0.25)}};
}

INSTANTIATE_TEST_SUITE_P(
    Occluders, ReferenceAgainstMonteCarlo,
    ::testing::Values(
        OccluderCase{"centred", {RectZ(0.25, 0.75, 0.25, 0.75, 0.5, false)}},
        OccluderCase{"offset", {RectZ(0.45, 0.95, 0.1, 0.6, 0.4, false)}},
        OccluderCase{"tilted", {Tilted()}},
        OccluderCase{"pair",
                     {RectZ(0.1, 0.5, 0.2, 0.6, 0.3, true), RectZ(0.3, 0.8, 0.4, 0.9, 0.6, false)}},
        OccluderCase{"touching", {{{{0.2, 0.5, 0}, {0.8, 0.5, 0}, {0.8, 0.5, 0.4}, {0.2, 0.5, 0.4}}}}},
        // Faces whose shadows meet along edges.
        OccluderCase{"box", BoxFaces(0.3, 0.7, 0.2, 0.9, 0.4, 0.6)},
        // A wall through both planes beside the pair: it blocks nothing, but it reaches every
        // receiver point's tangent plane, where its projection runs off to infinity.
        OccluderCase{"box_and_wall", [] {
                       auto o = BoxFaces(0.3, 0.7, 0.2, 0.9, 0.4, 0.6);
                       o.push_back({{{1.0, -1, -0.5}, {1.0, 2, -0.5}, {1.0, 2, 1.5}, {1.0, -1, 1.5}}});
                       return o;
                     }()}),
    [](const ::testing::TestParamInfo<OccluderCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace hrad
