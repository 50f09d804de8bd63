// Near cells: they tile the element, their form factors add up to the element's, and the
// cell means of the basis integrate it exactly.
#include "solver/near_cells.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/kernel.h"

namespace hrad {
namespace {

double PolygonArea(const NearCell& c) {
  Vec3 sum{0, 0, 0};
  for (int k = 0; k < c.n; ++k) sum += Cross(c.corners[k], c.corners[(k + 1) % c.n]);
  return 0.5 * Length(sum);
}

// A 0.43 x 0.025 strip in the plane x = 0 facing +x (a cabinet side piece), or a triangle.
PatchGeometry Geometry(Shape shape) {
  PatchGeometry g;
  g.shape = shape;
  g.origin = {0, 0, 0};
  g.edge_u = {0, 0.43, 0};
  g.edge_v = {0, 0, 0.025};
  g.normal = {1, 0, 0};  // u x v
  g.area = shape == Shape::kTriangle ? 0.5 * 0.43 * 0.025 : 0.43 * 0.025;
  g.diameter = std::sqrt(0.43 * 0.43 + 0.025 * 0.025);
  return g;
}

class NearCellsTest : public ::testing::TestWithParam<Shape> {};

TEST_P(NearCellsTest, TileTheElementAndSplitItsFormFactor) {
  const PatchGeometry g = Geometry(GetParam());
  const Element root;
  const ElementFrame f(g, root);
  Vec3 corners[4] = {f.origin, f.origin + f.u, f.origin + f.u + f.v, f.origin + f.v};
  const int n = GetParam() == Shape::kTriangle ? 3 : 4;
  if (n == 3) corners[2] = f.origin + f.v;
  for (int per_side : {0, 1, 3, 4}) {
    NearCell cells[kMaxNearCells];
    const int m = MakeNearCells(GetParam(), f, per_side, cells);
    ASSERT_GE(m, 1);
    ASSERT_LE(m, kMaxNearCells);
    if (per_side == 0) {
      EXPECT_EQ(m, 1);
    }
    if (per_side >= 3) {
      EXPECT_GT(m, 8) << "an elongated element gets cells along its length";
    }
    double area = 0;
    for (int k = 0; k < m; ++k) area += PolygonArea(cells[k]);
    EXPECT_NEAR(area, f.area, 1e-12 * f.area);
    // Receivers at right angles on the shared edge (a drawer top), near and touching.
    for (double d : {0.5, 0.05, 1e-3, 1e-6}) {
      const Vec3 x{d, 0.2, 0};
      const Vec3 nx{0, 0, 1};
      const double whole = PointPolygonFormFactor(x, nx, corners, n, g.normal);
      double sum = 0;
      for (int k = 0; k < m; ++k)
        sum += PointPolygonFormFactor(x, nx, cells[k].corners, cells[k].n, g.normal);
      EXPECT_NEAR(sum, whole, 1e-9 + 1e-9 * whole) << "per_side " << per_side << " d " << d;
      EXPECT_LE(sum, 0.5 + 1e-9);  // at right angles, at most half the hemisphere
    }
  }
}

TEST_P(NearCellsTest, CellMeansIntegrateTheBasisExactly) {
  const PatchGeometry g = Geometry(GetParam());
  const Element root;
  const ElementFrame f(g, root);
  for (int order = 1; order <= 3; ++order) {
    const Basis& basis = Basis::Get(GetParam(), order);
    for (int per_side : {0, 2, 4}) {
      NearCell cells[kMaxNearCells];
      const int m = MakeNearCells(GetParam(), f, per_side, cells);
      double integral[kMaxBasis] = {};
      for (int k = 0; k < m; ++k) {
        double means[kMaxBasis];
        CellBasisMeans(basis, cells[k], means);
        for (int i = 0; i < basis.count(); ++i) integral[i] += means[i] * PolygonArea(cells[k]);
      }
      // psi_0 == 1 and the others are orthogonal to it: mean 1 and 0 over the element.
      for (int i = 0; i < basis.count(); ++i)
        EXPECT_NEAR(integral[i] / f.area, i == 0 ? 1.0 : 0.0, 1e-9)
            << "order " << order << " per_side " << per_side << " psi_" << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, NearCellsTest,
                         ::testing::Values(Shape::kParallelogram, Shape::kTriangle),
                         [](const ::testing::TestParamInfo<Shape>& shape) {
                           return shape.param == Shape::kTriangle ? "triangle" : "parallelogram";
                         });

}  // namespace
}  // namespace hrad
