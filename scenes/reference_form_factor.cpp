// Occluded form factors for the tests, computed without any of the solver's code.
#include "scenes/reference_form_factor.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <stdexcept>

namespace hrad {
namespace {

struct P2 {
  double x, y;
};
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
double Cross2(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }

// Keeps the part of a convex polygon where f(p) > 0, f affine (Sutherland-Hodgman).
template <typename Point, typename F>
std::vector<Point> ClipPolygon(const std::vector<Point>& poly, F f) {
  std::vector<Point> out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % n];
    const double fa = f(a), fb = f(b);
    if (fa > 0) out.push_back(a);
    if ((fa > 0) != (fb > 0)) {
      const double t = fa / (fa - fb);
      out.push_back(a + (b - a) * t);
    }
  }
  return out;
}

P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
P2 operator*(P2 a, double s) { return {a.x * s, a.y * s}; }

double SignedArea2(const std::vector<P2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += Cross2(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// Strictly inside a counter-clockwise convex polygon.
bool Inside(const std::vector<P2>& poly, P2 p, double tol) {
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const P2 e = b - a;
    const double len = std::hypot(e.x, e.y);
    if (len == 0) continue;
    if (Cross2(e, p - a) / len <= tol) return false;
  }
  return true;
}

// The unit vector a quarter turn counter-clockwise from d.
P2 Left(P2 d) {
  const double len = std::hypot(d.x, d.y);
  return len == 0 ? P2{0, 0} : P2{-d.y / len, d.x / len};
}

// Parameters t in (0, 1) where segment ab crosses the edges of poly.
void Crossings(P2 a, P2 b, const std::vector<P2>& poly, std::vector<double>& ts) {
  const P2 d = b - a;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2 c = poly[i], e = poly[(i + 1) % poly.size()] - poly[i];
    const double den = Cross2(d, e);
    if (den == 0) continue;  // parallel (coincident edges are not supported)
    const double t = Cross2(c - a, e) / den;
    const double u = Cross2(c - a, d) / den;
    if (t > 0 && t < 1 && u >= 0 && u <= 1) ts.push_back(t);
  }
}

// Lambert's contribution of the oriented segment ab seen from x with normal nx.
double EdgeTerm(const Vec3& x, const Vec3& nx, const Vec3& a, const Vec3& b) {
  const Vec3 ua = Normalize(a - x), ub = Normalize(b - x);
  const Vec3 c = Cross(ua, ub);
  const double s = Length(c);
  if (s < 1e-300) return 0;
  return std::atan2(s, Dot(ua, ub)) * Dot(nx, c) / s;
}

}  // namespace

double FfParallel(double a, double b, double c) {
  const double X = a / c, Y = b / c;
  double t = std::log(std::sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y)));
  t += X * std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y));
  t += Y * std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X));
  return 2 / (std::numbers::pi * X * Y) * (t - X * std::atan(X) - Y * std::atan(Y));
}

double FfPerpendicular(double l, double w, double h) {
  const double H = h / l, W = w / l;
  const double s = std::sqrt(H * H + W * W);
  const double a = W * std::atan(1 / W) + H * std::atan(1 / H) - s * std::atan(1 / s);
  const double A = (1 + W * W) * (1 + H * H) / (1 + W * W + H * H);
  const double B = std::pow(W * W * (1 + W * W + H * H) / ((1 + W * W) * (W * W + H * H)), W * W);
  const double C = std::pow(H * H * (1 + H * H + W * W) / ((1 + H * H) * (H * H + W * W)), H * H);
  return (a + 0.25 * std::log(A * B * C)) / (std::numbers::pi * W);
}

Vec3 ConvexPolygon::Normal() const { return Normalize(Cross(v[1] - v[0], v[2] - v[0])); }

double ConvexPolygon::Area() const {
  Vec3 s{0, 0, 0};
  for (size_t i = 1; i + 1 < v.size(); ++i) s += Cross(v[i] - v[0], v[i + 1] - v[0]);
  return 0.5 * Length(s);
}

double VisibleFormFactor(const Vec3& x, const Vec3& nx, const ConvexPolygon& emitter,
                         const std::vector<ConvexPolygon>& occluders) {
  const Vec3 ne = emitter.Normal();
  const Vec3 o = emitter.v[0];
  const double hx = Dot(ne, x - o);
  if (hx <= 0) return 0;
  // An orthonormal frame of the emitter's plane, counter-clockwise about its normal.
  const Vec3 e1 = Normalize(emitter.v[1] - o), e2 = Cross(ne, e1);
  auto to2 = [&](const Vec3& p) { return P2{Dot(p - o, e1), Dot(p - o, e2)}; };
  auto to3 = [&](P2 p) { return o + e1 * p.x + e2 * p.y; };
  double scale = 0;
  for (const Vec3& p : emitter.v) scale = std::max(scale, Length(p - x));
  // The part of the emitter in front of x's tangent plane.
  std::vector<P2> region;
  for (const Vec3& p : emitter.v) region.push_back(to2(p));
  region = ClipPolygon(region, [&](P2 p) { return Dot(nx, to3(p) - x); });
  if (region.size() < 3) return 0;
  // The planes through x and each edge of the region grown by half about its centre,
  // oriented to keep the centre's side: the pyramid of segments from x to that larger
  // region. Each occluder's shadow on the emitter's plane, seen from x, is the part of the
  // occluder inside it (and between the two planes), projected from x. Only the region's
  // part of a shadow matters, and without the pyramid an occluder reaching x's tangent
  // plane (a wall meeting the receiver) projects to points up to 1e12 times the scene
  // away, where the boundary walk's tolerances mean nothing. Grown, so that the edges the
  // pyramid cuts stay outside the region instead of on its edges.
  P2 c2{0, 0};
  for (const P2& p : region) c2 = c2 + p;
  c2 = c2 * (1.0 / static_cast<double>(region.size()));
  const Vec3 centre = to3(c2);
  std::vector<Vec3> sides;
  for (size_t i = 0; i < region.size(); ++i) {
    const P2 a = c2 + (region[i] - c2) * 1.5, b = c2 + (region[(i + 1) % region.size()] - c2) * 1.5;
    const Vec3 n = Cross(to3(a) - x, to3(b) - x);
    sides.push_back(Dot(n, centre - x) >= 0 ? n : n * -1.0);
  }
  std::vector<std::vector<P2>> holes;
  for (const ConvexPolygon& occ : occluders) {
    std::vector<Vec3> part = occ.v;
    part = ClipPolygon(part, [&](const Vec3& p) { return Dot(ne, p - o) - 1e-12 * hx; });
    part = ClipPolygon(part, [&](const Vec3& p) { return hx * (1 - 1e-12) - Dot(ne, p - o); });
    part = ClipPolygon(part, [&](const Vec3& p) { return Dot(nx, p - x) - 1e-12 * scale; });
    for (const Vec3& n : sides) {
      if (part.size() < 3) break;
      part = ClipPolygon(part, [&](const Vec3& p) { return Dot(n, p - x); });
    }
    if (part.size() < 3) continue;
    std::vector<P2> shadow;
    for (const Vec3& p : part) shadow.push_back(to2(x + (p - x) * (hx / (hx - Dot(ne, p - o)))));
    const double area = SignedArea2(shadow);
    if (std::fabs(area) < 1e-24 * scale * scale) continue;
    if (area < 0) std::reverse(shadow.begin(), shadow.end());
    holes.push_back(std::move(shadow));
  }
  // The boundary of region minus the union of the holes: region edges outside every hole,
  // and hole edges (reversed) inside the region and outside the other holes.
  const double tol = 1e-13 * scale, side_step = 1e-9 * scale;
  double sum = 0;
  std::vector<double> ts;
  auto add_pieces = [&](P2 a, P2 b, int own_hole) {
    ts.assign({0.0, 1.0});
    if (own_hole >= 0) Crossings(a, b, region, ts);
    for (size_t j = 0; j < holes.size(); ++j)
      if (static_cast<int>(j) != own_hole) Crossings(a, b, holes[j], ts);
    std::sort(ts.begin(), ts.end());
    for (size_t k = 0; k + 1 < ts.size(); ++k) {
      if (ts[k + 1] - ts[k] <= 0) continue;
      const P2 m = a + (b - a) * (0.5 * (ts[k] + ts[k + 1]));
      if (own_hole >= 0 && !Inside(region, m, tol)) continue;
      // Whether the piece bounds the visible part is decided a step to its left, on the side
      // it faces (the region's inside; a hole's outside, its edges being walked reversed):
      // where two holes meet along an edge, the midpoint lies on the other's edge and the
      // test there turns on rounding.
      const P2 q = m + Left(b - a) * side_step;
      if (own_hole >= 0 && !Inside(region, q, 0)) continue;
      // Two holes on the same side of one edge (a table side's shadow within its top's) both
      // face it the same way; the first of them counts it. Counted by both, a box of six
      // faces let 13 % too much light past it in one test and all but 2 % in another.
      const P2 q_in = m - Left(b - a) * side_step;
      bool covered = false;
      for (size_t j = 0; j < holes.size() && !covered; ++j) {
        const int jj = static_cast<int>(j);
        covered = jj != own_hole &&
                  (Inside(holes[j], q, 0) || (own_hole >= 0 && jj < own_hole && Inside(holes[j], q_in, 0) &&
                                              !Inside(holes[j], m, tol)));
      }
      if (covered) continue;
      sum += EdgeTerm(x, nx, to3(a + (b - a) * ts[k]), to3(a + (b - a) * ts[k + 1]));
    }
  };
  for (size_t i = 0; i < region.size(); ++i) add_pieces(region[i], region[(i + 1) % region.size()], -1);
  for (size_t h = 0; h < holes.size(); ++h)
    for (size_t i = 0; i < holes[h].size(); ++i)
      add_pieces(holes[h][(i + 1) % holes[h].size()], holes[h][i], static_cast<int>(h));
  // Counter-clockwise about the emitter's normal, which points at x: the terms are negative.
  return std::max(0.0, -sum / (2 * std::numbers::pi));
}

namespace {

struct Rule {
  std::vector<double> x, w;  // on [0, 1]
};

Rule Gauss(int n) {
  Rule r;
  if (n == 3) {
    const double a = std::sqrt(0.6);
    r.x = {-a, 0, a};
    r.w = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  } else if (n == 5) {
    const double a = std::sqrt(5 - 2 * std::sqrt(10.0 / 7)) / 3;
    const double b = std::sqrt(5 + 2 * std::sqrt(10.0 / 7)) / 3;
    const double wa = (322 + 13 * std::sqrt(70.0)) / 900, wb = (322 - 13 * std::sqrt(70.0)) / 900;
    r.x = {-b, -a, 0, a, b};
    r.w = {wb, wa, 128.0 / 225, wa, wb};
  } else {
    throw std::invalid_argument("Gauss: n must be 3 or 5");
  }
  for (double& x : r.x) x = 0.5 * (x + 1);
  for (double& w : r.w) w *= 0.5;
  return r;
}

struct Cell {
  double u0, u1, v0, v1;
  double value, error;
  bool operator<(const Cell& o) const { return error < o.error; }
};

}  // namespace

ReferenceValue ReferenceFormFactor(const ConvexPolygon& receiver, const ConvexPolygon& emitter,
                                   const std::vector<ConvexPolygon>& occluders, double tolerance) {
  const bool triangle = receiver.v.size() == 3;
  if (!triangle && receiver.v.size() != 4)
    throw std::invalid_argument("ReferenceFormFactor: receiver must have 3 or 4 vertices");
  const Vec3 nr = receiver.Normal();
  const Vec3 o = receiver.v[0];
  const Vec3 a = receiver.v[1] - o;
  const Vec3 b = triangle ? receiver.v[2] - o : receiver.v[3] - o;
  const double jac = Length(Cross(a, b));  // parallelogram area; twice the triangle's
  static const Rule lo = Gauss(3), hi = Gauss(5);
  // Integral over the unit-square cell of FF dA; a triangle by the collapsed map
  // (s, t) = (u, (1 - u) v), dA = jac (1 - u) du dv.
  auto integrate = [&](const Rule& r, const Cell& c) {
    double sum = 0;
    for (size_t i = 0; i < r.x.size(); ++i)
      for (size_t j = 0; j < r.x.size(); ++j) {
        const double u = c.u0 + (c.u1 - c.u0) * r.x[i], v = c.v0 + (c.v1 - c.v0) * r.x[j];
        const double s = u, t = triangle ? (1 - u) * v : v;
        const double w = r.w[i] * r.w[j] * (triangle ? 1 - u : 1.0);
        sum += w * VisibleFormFactor(o + a * s + b * t, nr, emitter, occluders);
      }
    return sum * jac * (c.u1 - c.u0) * (c.v1 - c.v0);
  };
  auto make = [&](double u0, double u1, double v0, double v1) {
    Cell c{u0, u1, v0, v1, 0, 0};
    c.value = integrate(hi, c);
    c.error = std::fabs(c.value - integrate(lo, c));
    return c;
  };
  const double area = triangle ? 0.5 * jac : jac;
  std::priority_queue<Cell> cells;
  cells.push(make(0, 1, 0, 1));
  double total_error = cells.top().error;
  // Split the worst cell until the summed estimate is below the tolerance (times the area:
  // the value is a mean over the receiver). Start from 4 x 4 so that a lucky coarse
  // agreement cannot stop it.
  int splits = 0;
  while ((total_error > tolerance * area || splits < 5) && cells.size() < 400000) {
    const Cell c = cells.top();
    cells.pop();
    total_error -= c.error;
    const double um = 0.5 * (c.u0 + c.u1), vm = 0.5 * (c.v0 + c.v1);
    for (const Cell& k : {make(c.u0, um, c.v0, vm), make(um, c.u1, c.v0, vm),
                          make(c.u0, um, vm, c.v1), make(um, c.u1, vm, c.v1)}) {
      total_error += k.error;
      cells.push(k);
    }
    ++splits;
  }
  ReferenceValue r;
  r.cells = static_cast<int>(cells.size());
  double value = 0, error = 0;
  while (!cells.empty()) {
    value += cells.top().value;
    error += cells.top().error;
    cells.pop();
  }
  r.value = value / area;
  r.error = error / area;
  return r;
}

}  // namespace hrad
