// Tessellation of MGF primitives, vertex order and frames as in mgflib.
#include "scenes/mgf_primitives.h"

#include <algorithm>
#include <cmath>

namespace hrad {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Keeps vertex 0 and reverses the rest: the same polygon, facing the other way.
std::vector<Vec3> Reversed(std::vector<Vec3> polygon) {
  if (polygon.size() > 1) std::reverse(polygon.begin() + 1, polygon.end());
  return polygon;
}

// Two unit vectors completing w (unit) to a right-handed frame, as mgflib picks them.
void MakeAxes(const Vec3& w, Vec3& u, Vec3& v) {
  Vec3 e{0, 0, 0};
  if (std::fabs(w.x) < 0.6) {
    e.x = 1;
  } else if (std::fabs(w.y) < 0.6) {
    e.y = 1;
  } else {
    e.z = 1;
  }
  u = Normalize(Cross(e, w));
  v = Cross(w, u);
}

Vec3 CirclePoint(const Vec3& u, const Vec3& v, int k, int segments = kMgfCircleSegments) {
  const double a = 2 * kPi * k / segments;
  return u * std::cos(a) + v * std::sin(a);
}

}  // namespace

Polygons MgfSphere(const Vec3& c, double r) {
  const auto at = [&](int band, int k) {
    const double theta = kPi * band / kMgfSphereBands;
    if (band == 0 || band == kMgfSphereBands) return c + Vec3{0, 0, std::fabs(r) * std::cos(theta)};
    return c + (CirclePoint({1, 0, 0}, {0, 1, 0}, k) * std::sin(theta) +
                Vec3{0, 0, std::cos(theta)}) *
                   std::fabs(r);
  };
  Polygons out;
  for (int band = 0; band < kMgfSphereBands; ++band) {
    for (int k = 0; k < kMgfCircleSegments; ++k) {
      std::vector<Vec3> polygon{at(band, k), at(band + 1, k)};
      if (band + 1 < kMgfSphereBands) polygon.push_back(at(band + 1, k + 1));
      if (band > 0) polygon.push_back(at(band, k + 1));
      out.push_back(r > 0 ? polygon : Reversed(polygon));
    }
  }
  return out;
}

Polygons MgfCone(const Vec3& p1, double r1, const Vec3& p2, double r2) {
  Vec3 u, v;
  MakeAxes(Normalize(p1 - p2), u, v);
  const bool inward = r1 < 0 || r2 < 0;
  r1 = std::fabs(r1);
  r2 = std::fabs(r2);
  Polygons out;
  for (int k = 0; k < kMgfCircleSegments; ++k) {
    const Vec3 d0 = CirclePoint(u, v, k), d1 = CirclePoint(u, v, k + 1);
    std::vector<Vec3> polygon;  // p1 side, p2 side, p2 side, p1 side, as in mgflib
    polygon.push_back(p1 + d0 * r1);
    polygon.push_back(p2 + d0 * r2);
    if (r2 > 0) polygon.push_back(p2 + d1 * r2);
    if (r1 > 0) polygon.push_back(p1 + d1 * r1);
    out.push_back(inward ? Reversed(polygon) : polygon);
  }
  return out;
}

Polygons MgfRing(const Vec3& c, const Vec3& normal, double rmin, double rmax) {
  Vec3 u, v;
  MakeAxes(Normalize(normal), u, v);
  Polygons out;
  for (int k = 0; k < kMgfCircleSegments; ++k) {
    const Vec3 d0 = CirclePoint(u, v, k), d1 = CirclePoint(u, v, k + 1);
    if (rmin == 0) {
      out.push_back({c, c + d0 * rmax, c + d1 * rmax});
    } else {
      out.push_back({c + d0 * rmin, c + d0 * rmax, c + d1 * rmax, c + d1 * rmin});
    }
  }
  return out;
}

Polygons MgfTorus(const Vec3& c, const Vec3& normal, double rmin, double rmax) {
  const bool inward = rmin < 0 || rmax < 0;
  const double major = 0.5 * (std::fabs(rmin) + std::fabs(rmax));
  const double tube = 0.5 * (std::fabs(rmax) - std::fabs(rmin));
  Vec3 u, v;
  const Vec3 n = Normalize(normal);
  MakeAxes(n, u, v);
  // (k, j): k-th step about the axis, j-th about the tube (0 at the outer equator).
  const auto at = [&](int k, int j) {
    const Vec3 radial = CirclePoint(u, v, k);
    const double phi = 2 * kPi * j / kMgfTubeSegments;
    return c + radial * (major + tube * std::cos(phi)) + n * (tube * std::sin(phi));
  };
  Polygons out;
  for (int k = 0; k < kMgfCircleSegments; ++k) {
    for (int j = 0; j < kMgfTubeSegments; ++j) {
      std::vector<Vec3> quad{at(k, j), at(k + 1, j), at(k + 1, j + 1), at(k, j + 1)};
      // With rmin 0 the tube meets the axis: the two points there are one.
      quad.erase(std::unique(quad.begin(), quad.end()), quad.end());
      out.push_back(inward ? Reversed(quad) : quad);
    }
  }
  return out;
}

Polygons MgfPrism(const std::vector<Vec3>& base, const Vec3& normal, double length) {
  const Vec3 shift = normal * length;
  std::vector<Vec3> top;
  for (const Vec3& p : base) top.push_back(p - shift);
  const size_t n = base.size();
  Polygons out;
  for (size_t i = 0; i < n; ++i) {
    const size_t prev = (i + n - 1) % n;
    out.push_back({top[i], base[i], base[prev], top[prev]});
  }
  out.push_back({top.rbegin(), top.rend()});
  out.push_back(base);
  return out;
}

}  // namespace hrad
