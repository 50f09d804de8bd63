// Polygon geometry: validity checks and ear clipping, all in a frame scaled to the polygon.
#include "scenes/polygon.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "scenes/scene.h"

namespace hrad {
namespace {

struct P2 {
  double x, y;
};
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
double Cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
double Dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
// Twice the signed area of triangle (a, b, c): positive when counter-clockwise.
double Orient(P2 a, P2 b, P2 c) { return Cross(b - a, c - a); }

double PointSegmentDistance(P2 p, P2 a, P2 b) {
  const P2 ab = b - a;
  const double len2 = Dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(Dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  const P2 d = p - P2{a.x + ab.x * t, a.y + ab.y * t};
  return std::sqrt(Dot(d, d));
}

// Segments ab and cd cross, or come within eps of each other.
bool SegmentsTouch(P2 a, P2 b, P2 c, P2 d, double eps) {
  const double d1 = Orient(a, b, c), d2 = Orient(a, b, d);
  const double d3 = Orient(c, d, a), d4 = Orient(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  return PointSegmentDistance(c, a, b) <= eps || PointSegmentDistance(d, a, b) <= eps ||
         PointSegmentDistance(a, c, d) <= eps || PointSegmentDistance(b, c, d) <= eps;
}

Vec3 Centroid(std::span<const Vec3> v) {
  Vec3 c;
  for (const Vec3& p : v) c += p;
  return c / static_cast<double>(v.size());
}

// The polygon in its own plane, centred and scaled to unit diameter so that every 2D
// tolerance is absolute; counter-clockwise (positive area) about the Newell normal.
std::vector<P2> Flatten(std::span<const Vec3> v) {
  const Vec3 n = Normalize(NewellNormal(v));
  const Vec3 axis = std::fabs(n.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = Normalize(Cross(axis, n));
  const Vec3 w = Cross(n, u);  // (u, w, n) is right-handed
  const Vec3 centre = Centroid(v);
  const double scale = 1.0 / Diameter(v);
  std::vector<P2> out;
  out.reserve(v.size());
  for (const Vec3& p : v) out.push_back({Dot(p - centre, u) * scale, Dot(p - centre, w) * scale});
  return out;
}

std::string Edge(int i, int n) { return std::to_string(i) + "-" + std::to_string((i + 1) % n); }

}  // namespace

Vec3 NewellNormal(std::span<const Vec3> v) {
  // Relative to v[0], which keeps the sum accurate far from the origin.
  Vec3 n;
  for (size_t i = 1; i + 1 < v.size(); ++i) n += Cross(v[i] - v[0], v[i + 1] - v[0]);
  return n;
}

double Diameter(std::span<const Vec3> v) {
  double d2 = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    for (size_t j = i + 1; j < v.size(); ++j) d2 = std::max(d2, LengthSquared(v[i] - v[j]));
  }
  return std::sqrt(d2);
}

double PlanarityTolerance(std::span<const Vec3> v, double diameter) {
  double magnitude = 0;
  for (const Vec3& p : v)
    magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  return std::max(kPlanarityTolerance * diameter, kCoordinatePrecision * magnitude);
}

std::optional<PolygonIssue> CheckPolygon(std::span<const Vec3> v) {
  const int n = static_cast<int>(v.size());
  if (n < 3) {
    return PolygonIssue{"a polygon needs at least 3 vertices, got " + std::to_string(n)};
  }
  for (int i = 0; i < n; ++i) {
    if (!IsFinite(v[i])) {
      return PolygonIssue{"vertex " + std::to_string(i) + " is not finite (" +
                              FormatNumber(v[i].x) + ", " + FormatNumber(v[i].y) + ", " +
                              FormatNumber(v[i].z) + ")",
                          i};
    }
  }
  const double d = Diameter(v);
  if (!std::isfinite(d)) return PolygonIssue{"coordinates are too large to measure"};
  if (d == 0) return PolygonIssue{"all vertices coincide (zero area)"};
  for (int j = 1; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      if (Length(v[i] - v[j]) <= kCoincidentTolerance * d) {
        return PolygonIssue{
            "vertex " + std::to_string(j) + " coincides with vertex " + std::to_string(i), j};
      }
    }
  }

  const Vec3 normal = NewellNormal(v);
  if (0.5 * Length(normal) <= kZeroAreaTolerance * d * d) {
    // Either a line (collinear, within a loose 1e-6 since the area is already ~0) or
    // lobes of opposite orientation that cancel out.
    int a = 0, b = 1;
    for (int j = 1; j < n; ++j) {
      for (int i = 0; i < j; ++i) {
        if (LengthSquared(v[i] - v[j]) > LengthSquared(v[a] - v[b])) a = i, b = j;
      }
    }
    const Vec3 axis = Normalize(v[b] - v[a]);
    for (int i = 0; i < n; ++i) {
      if (Length(Cross(v[i] - v[a], axis)) > 1e-6 * d) {
        return PolygonIssue{"zero area: its signed area cancels out, so it crosses itself"};
      }
    }
    return PolygonIssue{"zero area: its vertices are collinear"};
  }

  const Vec3 unit = Normalize(normal);
  const Vec3 centre = Centroid(v);
  int worst = 0;
  double worst_distance = 0;
  for (int i = 0; i < n; ++i) {
    const double distance = std::fabs(Dot(v[i] - centre, unit));
    if (distance > worst_distance) worst = i, worst_distance = distance;
  }
  if (const double tolerance = PlanarityTolerance(v, d); worst_distance > tolerance) {
    return PolygonIssue{"not planar: vertex " + std::to_string(worst) + " is " +
                            FormatNumber(worst_distance, 3) +
                            " from the best-fit plane (tolerance " + FormatNumber(tolerance, 3) +
                            ": the larger of 1e-5 x diameter " + FormatNumber(d, 3) +
                            " and 4e-7 x the largest coordinate)",
                        worst};
  }

  // Simple: no two edges meet except neighbours at their shared vertex, and those do not
  // fold back onto each other.
  const std::vector<P2> p = Flatten(v);
  const double eps = kCoincidentTolerance;
  for (int i = 0; i < n; ++i) {
    const P2 a = p[(i + n - 1) % n], b = p[i], c = p[(i + 1) % n];
    if (Dot(b - a, c - b) < 0 &&
        (PointSegmentDistance(a, b, c) <= eps || PointSegmentDistance(c, a, b) <= eps)) {
      return PolygonIssue{"not simple: it folds back on itself at vertex " + std::to_string(i), i};
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through vertex 0
      if (SegmentsTouch(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n], eps)) {
        return PolygonIssue{"not simple: edges " + Edge(i, n) + " and " + Edge(j, n) +
                                " intersect (vertices counted from 0)",
                            j};
      }
    }
  }
  return std::nullopt;
}

bool IsParallelogram(std::span<const Vec3> v) {
  return v.size() == 4 &&
         Length(v[0] + v[2] - v[1] - v[3]) <= kParallelogramTolerance * Diameter(v);
}

std::vector<std::array<int, 3>> Triangulate(std::span<const Vec3> v) {
  const int n = static_cast<int>(v.size());
  if (n < 3) return {};
  if (n == 3) return {{0, 1, 2}};
  const std::vector<P2> p = Flatten(v);
  const double eps = 2 * kZeroAreaTolerance;  // on Orient values, which are twice an area

  std::vector<int> prev(n), next(n);
  std::vector<char> alive(n, 1), ear(n, 0);
  for (int i = 0; i < n; ++i) prev[i] = (i + n - 1) % n, next[i] = (i + 1) % n;
  int remaining = n, head = 0;
  auto remove = [&](int i) {
    next[prev[i]] = next[i];
    prev[next[i]] = prev[i];
    alive[i] = 0;
    if (head == i) head = next[i];
    --remaining;
  };
  auto corner = [&](int i) { return Orient(p[prev[i]], p[i], p[next[i]]); };
  // A vertex on a straight stretch: its triangle would have no area, so it is dropped.
  auto straight = [&](int i) {
    return std::fabs(corner(i)) <= eps && Dot(p[i] - p[prev[i]], p[next[i]] - p[i]) > 0;
  };
  auto is_ear = [&](int i) {
    if (corner(i) <= 0) return false;
    const P2 a = p[prev[i]], b = p[i], c = p[next[i]];
    for (int j = next[next[i]]; j != prev[i]; j = next[j]) {
      if (Orient(a, b, p[j]) >= -eps && Orient(b, c, p[j]) >= -eps && Orient(c, a, p[j]) >= -eps) {
        return false;  // p[j] inside or on the candidate triangle
      }
    }
    return true;
  };
  // Fatter triangles mesh better: 0 for a sliver, largest for an equilateral one.
  auto quality = [&](int i) {
    const P2 a = p[prev[i]], b = p[i], c = p[next[i]];
    return corner(i) / (Dot(b - a, b - a) + Dot(c - b, c - b) + Dot(a - c, a - c));
  };

  std::vector<int> dirty(n);
  for (int i = 0; i < n; ++i) dirty[i] = i;
  // Drops straight vertices among `dirty` (and any this straightens), then re-rates ears.
  // Only a clipped or dropped vertex's neighbours change shape, so only they are re-rated.
  auto refresh = [&] {
    while (!dirty.empty()) {
      const int j = dirty.back();
      dirty.pop_back();
      if (!alive[j]) continue;
      if (remaining > 3 && straight(j)) {
        dirty.push_back(prev[j]);
        dirty.push_back(next[j]);
        remove(j);
        continue;
      }
      ear[j] = is_ear(j);
    }
  };

  std::vector<std::array<int, 3>> triangles;
  refresh();
  while (remaining > 3) {
    int best = -1;
    for (int pass = 0; pass < 2 && best < 0; ++pass) {
      if (pass == 1) {  // removing a blocker can make a distant vertex an ear: re-rate all
        for (int i = head, k = 0; k < remaining; i = next[i], ++k) ear[i] = is_ear(i);
      }
      double best_quality = -1;
      for (int i = head, k = 0; k < remaining; i = next[i], ++k) {
        if (ear[i] && quality(i) > best_quality) best = i, best_quality = quality(i);
      }
    }
    if (best < 0) return {};
    triangles.push_back({prev[best], best, next[best]});
    dirty = {prev[best], next[best]};
    remove(best);
    refresh();
  }
  if (corner(head) > eps) triangles.push_back({prev[head], head, next[head]});

  // The triangles must tile the polygon: all counter-clockwise, areas adding up.
  double polygon_area = 0, sum = 0;
  for (int i = 0; i < n; ++i) polygon_area += Cross(p[i], p[(i + 1) % n]);
  for (const auto& t : triangles) {
    const double a = Orient(p[t[0]], p[t[1]], p[t[2]]);
    if (a <= 0) return {};
    sum += a;
  }
  if (std::fabs(sum - polygon_area) > 1e-9 * polygon_area + 2 * n * eps) return {};
  return triangles;
}

}  // namespace hrad
