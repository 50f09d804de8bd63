// Face repair: every face a file can legally (or nearly) hold becomes triangles that tile it
// exactly (area, facing), or is dropped with a reason; faces needing nothing are untouched.
#include "scenes/face_repair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace hrad {
namespace {

double Area(const RepairedFace& f) {
  if (f.triangles.empty()) return 0.5 * Length(NewellNormal(f.vertices));
  double a = 0;
  for (const auto& t : f.triangles) {
    a += 0.5 * Length(Cross(f.vertices[t[1]] - f.vertices[t[0]], f.vertices[t[2]] - f.vertices[t[0]]));
  }
  return a;
}

// Every triangle faces along `normal`.
void ExpectFacing(const RepairedFace& f, const Vec3& normal) {
  for (const auto& t : f.triangles) {
    const Vec3 n = Cross(f.vertices[t[1]] - f.vertices[t[0]], f.vertices[t[2]] - f.vertices[t[0]]);
    EXPECT_GT(Dot(n, normal), 0);
  }
}

using Contours = std::vector<std::vector<Vec3>>;

TEST(FaceRepair, SimpleFacesAreUntouched) {
  const Contours square{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
  const RepairedFace f = RepairFace(square);
  EXPECT_EQ(f.repair, FaceRepair::kNone);
  EXPECT_TRUE(f.triangles.empty());
  EXPECT_EQ(f.vertices, square[0]);
}

TEST(FaceRepair, RepeatedVerticesInARowAreDropped) {
  const Contours square{{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}}};
  const RepairedFace f = RepairFace(square);
  EXPECT_EQ(f.repair, FaceRepair::kRepeated);
  EXPECT_EQ(f.vertices.size(), 4u);
  EXPECT_TRUE(f.triangles.empty());
}

// The MGF specification's window: "f v1 v2 v3 v4 v5 v6 v7 v8 v5 v4", the hole the other way
// round, the seam v4-v5 walked both ways.
TEST(FaceRepair, SeamsCutHoles) {
  const Vec3 v1{0, 0, 0}, v2{4, 0, 0}, v3{4, 3, 0}, v4{0, 3, 0};
  const Vec3 v5{1, 2, 0}, v6{3, 2, 0}, v7{3, 1, 0}, v8{1, 1, 0};
  const RepairedFace f = RepairFace(Contours{{v1, v2, v3, v4, v5, v6, v7, v8, v5, v4}});
  EXPECT_EQ(f.repair, FaceRepair::kHoles) << f.detail;
  EXPECT_NEAR(Area(f), 12 - 2, 1e-12);
  ExpectFacing(f, {0, 0, 1});
  // No triangle covers the hole: its centre is outside every one.
  for (const auto& t : f.triangles) {
    const Vec3 c = (f.vertices[t[0]] + f.vertices[t[1]] + f.vertices[t[2]]) / 3.0;
    EXPECT_FALSE(c.x > 1 && c.x < 3 && c.y > 1 && c.y < 2);
  }
}

// A hole walked the same way round as the face (the specification calls it "twisted"):
// the even-odd rule still cuts it, and says the contours meant otherwise.
TEST(FaceRepair, TwistedSeamsAreSaid) {
  const Vec3 v1{0, 0, 0}, v2{4, 0, 0}, v3{4, 3, 0}, v4{0, 3, 0};
  const Vec3 v5{1, 2, 0}, v6{1, 1, 0}, v7{3, 1, 0}, v8{3, 2, 0};
  const RepairedFace f = RepairFace(Contours{{v1, v2, v3, v4, v5, v6, v7, v8, v5, v4}});
  EXPECT_EQ(f.repair, FaceRepair::kCrossing);
  EXPECT_NEAR(Area(f), 10, 1e-12);
  EXPECT_NE(f.detail.find("its contours 14"), std::string::npos) << f.detail;
}

TEST(FaceRepair, ContoursCutHolesInEitherOrientation) {
  const std::vector<Vec3> outer{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}};
  const std::vector<Vec3> hole_ccw{{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}};
  const std::vector<Vec3> hole_cw{{3, 3, 0}, {3, 2.5, 0}, {2.5, 2.5, 0}, {2.5, 3, 0}};
  const RepairedFace f = RepairFace(Contours{outer, hole_ccw, hole_cw});
  EXPECT_EQ(f.repair, FaceRepair::kHoles);
  EXPECT_NEAR(Area(f), 16 - 1 - 0.25, 1e-12);
  ExpectFacing(f, {0, 0, 1});
  // Facing follows the outer contour.
  const std::vector<Vec3> reversed{outer[0], outer[3], outer[2], outer[1]};
  ExpectFacing(RepairFace(Contours{reversed, hole_ccw}), {0, 0, -1});
}

TEST(FaceRepair, NonPlanarFacesAreTriangulatedOnTheirOwnVertices) {
  // A quad with one corner lifted by 1 % of its size: two triangles on its four vertices.
  const Contours bent{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0.01}, {0, 1, 0}}};
  const RepairedFace f = RepairFace(bent);
  EXPECT_EQ(f.repair, FaceRepair::kNonPlanar);
  ASSERT_EQ(f.triangles.size(), 2u);
  EXPECT_EQ(f.vertices.size(), 4u);  // no new points
  ExpectFacing(f, {0, 0, 1});
  EXPECT_NE(f.detail.find("not planar"), std::string::npos) << f.detail;
  // A float's rounding far from the origin is not "non-planar".
  const Contours far{{{1000, 0, 0}, {1000.01, 0, 0}, {1000.01, 0.01, 1e-6}, {1000, 0.01, 0}}};
  EXPECT_EQ(RepairFace(far).repair, FaceRepair::kNone);
}

TEST(FaceRepair, SelfCrossingFacesFollowTheEvenOddRule) {
  // A bow tie with unequal lobes: both lobes kept as triangles, all facing the face's
  // (Newell) normal, the larger lobe's way.
  const Contours bow{{{0, 0, 0}, {2, 1, 0}, {2, 0, 0}, {0, 2, 0}}};
  const RepairedFace f = RepairFace(bow);
  EXPECT_EQ(f.repair, FaceRepair::kCrossing);
  ASSERT_FALSE(f.triangles.empty());
  EXPECT_EQ(f.vertices.size(), 5u);  // the crossing point, (4/3, 2/3), was added
  EXPECT_NEAR(f.vertices[4].x, 4.0 / 3, 1e-12);
  EXPECT_NEAR(f.vertices[4].y, 2.0 / 3, 1e-12);
  // Both lobes: the triangle (0,0) (4/3,2/3) (0,2) and (4/3,2/3) (2,1) (2,0).
  EXPECT_NEAR(Area(f), 4.0 / 3 + 1.0 / 3, 1e-12);
  const Vec3 n = NewellNormal(bow[0]);
  ExpectFacing(f, n);
}

// A face that touches itself: a vertex 1e-10 from the opposite edge. The sliver between
// them is no triangle the builder takes; the rest is kept.
TEST(FaceRepair, NearlyTouchingFacesKeepOnlyValidTriangles) {
  const Contours touch{{{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 1e-10, 0}, {0, 2, 0}}};
  const RepairedFace f = RepairFace(touch);
  EXPECT_EQ(f.repair, FaceRepair::kCrossing);
  for (const auto& t : f.triangles) {
    EXPECT_FALSE(CheckPolygon(std::vector<Vec3>{f.vertices[t[0]], f.vertices[t[1]], f.vertices[t[2]]}));
  }
  EXPECT_NEAR(Area(f), 2, 1e-6);  // the two lobes, 1 each
}

// A vertex within 1e-9 of its neighbour (merged) in a bent face: the merged vertex is no
// point of the triangulation.
TEST(FaceRepair, NearDuplicatesAreMergedBeforeTriangulating) {
  const Contours bent{{{0, 0, 0}, {1, 0, 0}, {0.9999999995, 5e-10, 0}, {1, 1, 0.1}, {0, 1, 0}}};
  const RepairedFace f = RepairFace(bent);
  EXPECT_EQ(f.repair, FaceRepair::kNonPlanar);
  EXPECT_EQ(f.vertices.size(), 4u);
  EXPECT_EQ(f.triangles.size(), 2u);
}

TEST(FaceRepair, HolesOutsideTheFaceAreSaid) {
  const std::vector<Vec3> outer{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<Vec3> away{{2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {2, 1, 0}};
  const RepairedFace f = RepairFace(Contours{outer, away});
  EXPECT_EQ(f.repair, FaceRepair::kCrossing);
  EXPECT_NE(f.detail.find("even-odd"), std::string::npos) << f.detail;
}

TEST(FaceRepair, LargeFacesAreTriangulatedWithoutWarning) {
  // A 2000-gon: no quadratic checks, and no repair to report.
  std::vector<Vec3> circle;
  for (int i = 0; i < 2000; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / 2000;
    circle.push_back({std::cos(a), std::sin(a), 0});
  }
  const RepairedFace f = RepairFace(Contours{circle});
  EXPECT_EQ(f.repair, FaceRepair::kNone);
  EXPECT_EQ(f.triangles.size(), 1998u);
  EXPECT_NEAR(Area(f), 0.5 * Length(NewellNormal(circle)), 1e-9);
}

TEST(FaceRepair, FacesWithoutAreaAreDropped) {
  EXPECT_EQ(RepairFace(Contours{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}}).repair, FaceRepair::kDegenerate);
  EXPECT_EQ(RepairFace(Contours{{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}}).repair, FaceRepair::kDegenerate);
  EXPECT_EQ(RepairFace(Contours{{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}}).repair, FaceRepair::kDegenerate);
  // Collinear but for a vertex 1e-14 of the size off the line.
  EXPECT_EQ(RepairFace(Contours{{{0, 0, 0}, {1, 0, 0}, {0.5, 1e-14, 0}}}).repair,
            FaceRepair::kDegenerate);
}

// Random polygons of every kind (star-shaped, bent, with repeated vertices, crossing): the
// repair never throws, and whatever it keeps is non-degenerate triangles with indices in
// range, facing the face's way.
TEST(FaceRepair, RandomFacesGiveValidTriangles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 3 + static_cast<int>(u(rng) * 12);
    std::vector<Vec3> polygon;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * 3.14159265358979 * (i + 0.8 * u(rng)) / n;
      const double r = trial % 3 == 0 ? 0.2 + u(rng) : 1;
      polygon.push_back({r * std::cos(a), r * std::sin(a), trial % 4 == 1 ? 0.05 * u(rng) : 0});
      if (trial % 5 == 2 && u(rng) < 0.2) polygon.push_back(polygon.back());
    }
    if (trial % 7 == 3) std::swap(polygon[0], polygon[n / 2]);  // crossing
    if (trial % 11 == 4) polygon.push_back(polygon[0] + Vec3{1e-10, 0, 0});  // near repeat
    if (trial % 13 == 5) {  // a vertex pulled to within 1e-10 of the opposite side
      polygon[n / 2] = polygon[0] * (1 - 1e-10);
    }
    const RepairedFace f = RepairFace(Contours{polygon});
    if (f.repair == FaceRepair::kDegenerate) continue;
    for (const auto& t : f.triangles) {
      for (int k : t) {
        ASSERT_GE(k, 0);
        ASSERT_LT(k, static_cast<int>(f.vertices.size()));
      }
      ASSERT_FALSE(CheckPolygon(std::vector<Vec3>{f.vertices[t[0]], f.vertices[t[1]],
                                                  f.vertices[t[2]]}))
          << "trial " << trial;
    }
    if (f.triangles.empty()) {
      ASSERT_FALSE(CheckPolygon(f.vertices)) << "trial " << trial;
    }
  }
}

TEST(FaceRepair, DuplicatesAreTheSameLoopFacingTheSameWay) {
  DuplicateFaces seen;
  const std::vector<Vec3> a{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec3> rotated{{1, 0, 0}, {0, 1, 0}, {0, 0, 0}};
  const std::vector<Vec3> reversed{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  EXPECT_FALSE(seen.Seen(a));
  EXPECT_TRUE(seen.Seen(rotated));
  EXPECT_FALSE(seen.Seen(reversed));  // back to back: two faces
  EXPECT_TRUE(seen.Seen(reversed));
}

}  // namespace
}  // namespace hrad
