#include "solver/near_cells.h"

#include <algorithm>
#include <cmath>

namespace hrad {
namespace {

// Triangle cells: midpoint subdivision `levels` times (4^levels similar triangles), in
// element coordinates, each counter-clockwise like the reference triangle.
struct Tri {
  double p[3][2];
};

void SplitTriangle(const Tri& t, int levels, const ElementFrame& f, NearCell* cells, int* n) {
  if (levels == 0) {
    NearCell& c = cells[(*n)++];
    c.n = 3;
    for (int k = 0; k < 3; ++k) {
      c.corners[k] = f.Point(t.p[k][0], t.p[k][1]);
      c.st[k][0] = t.p[k][0];
      c.st[k][1] = t.p[k][1];
    }
    return;
  }
  double m[3][2];  // midpoints of edges 01, 12, 20
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 2; ++a) m[k][a] = 0.5 * (t.p[k][a] + t.p[(k + 1) % 3][a]);
  auto tri = [](const double* a, const double* b, const double* c) {
    return Tri{{{a[0], a[1]}, {b[0], b[1]}, {c[0], c[1]}}};
  };
  SplitTriangle(tri(t.p[0], m[0], m[2]), levels - 1, f, cells, n);
  SplitTriangle(tri(m[0], t.p[1], m[1]), levels - 1, f, cells, n);
  SplitTriangle(tri(m[2], m[1], t.p[2]), levels - 1, f, cells, n);
  SplitTriangle(tri(m[0], m[1], m[2]), levels - 1, f, cells, n);
}

}  // namespace

int MakeNearCells(Shape shape, const ElementFrame& f, int per_side, NearCell* cells) {
  int n = 0;
  if (shape == Shape::kTriangle) {
    if (per_side <= 0) {  // the element itself
      SplitTriangle(Tri{{{0, 0}, {1, 0}, {0, 1}}}, 0, f, cells, &n);
      return n;
    }
    // Midpoint subdivision keeps the shape: one level for 2 per side, two for more.
    const int levels = per_side <= 2 ? 1 : 2;
    SplitTriangle(Tri{{{0, 0}, {1, 0}, {0, 1}}}, levels, f, cells, &n);
    return n;
  }
  const bool whole = per_side <= 0;
  const double lu = Length(f.u), lv = Length(f.v);
  const double shorter = std::max(std::min(lu, lv), 1e-300);
  int nu = whole ? 1 : std::max(1, static_cast<int>(std::ceil(per_side * lu / shorter - 1e-9)));
  int nv = whole ? 1 : std::max(1, static_cast<int>(std::ceil(per_side * lv / shorter - 1e-9)));
  while (nu * nv > kMaxNearCells) {  // very elongated: coarser along the long side
    if (nu >= nv)
      --nu;
    else
      --nv;
  }
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double s0 = static_cast<double>(i) / nu, s1 = static_cast<double>(i + 1) / nu;
      const double t0 = static_cast<double>(j) / nv, t1 = static_cast<double>(j + 1) / nv;
      NearCell& c = cells[n++];
      c.n = 4;
      c.corners[0] = f.Point(s0, t0);
      c.corners[1] = f.Point(s1, t0);
      c.corners[2] = f.Point(s1, t1);
      c.corners[3] = f.Point(s0, t1);
      const double st[4][2] = {{s0, t0}, {s1, t0}, {s1, t1}, {s0, t1}};
      std::copy(&st[0][0], &st[0][0] + 8, &c.st[0][0]);
    }
  return n;
}

void CellBasisMeans(const Basis& basis, const NearCell& cell, double* means) {
  const int m = basis.count();
  double psi[kMaxBasis];
  auto add = [&](double s, double t, double w) {
    basis.Evaluate(s, t, psi);
    for (int i = 0; i < m; ++i) means[i] += w * psi[i];
  };
  std::fill(means, means + m, 0.0);
  if (cell.n == 3) {
    const double(*p)[2] = cell.st;
    if (basis.order() <= 2) {  // linear: the centroid
      add((p[0][0] + p[1][0] + p[2][0]) / 3, (p[0][1] + p[1][1] + p[2][1]) / 3, 1);
      return;
    }
    for (int k = 0; k < 3; ++k)  // edge midpoints, weights 1/3: exact for quadratics
      add(0.5 * (p[k][0] + p[(k + 1) % 3][0]), 0.5 * (p[k][1] + p[(k + 1) % 3][1]), 1.0 / 3);
    return;
  }
  const double s0 = cell.st[0][0], s1 = cell.st[2][0], t0 = cell.st[0][1], t1 = cell.st[2][1];
  if (basis.order() <= 2) {  // bilinear: the centre
    add(0.5 * (s0 + s1), 0.5 * (t0 + t1), 1);
    return;
  }
  // 2 x 2 Gauss-Legendre: exact for bicubics.
  static constexpr double x[2] = {0.21132486540518713, 0.7886751345948129};
  for (double a : x)
    for (double b : x) add(s0 + (s1 - s0) * a, t0 + (t1 - t0) * b, 0.25);
}

}  // namespace hrad
