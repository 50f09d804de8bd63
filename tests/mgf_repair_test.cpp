// MGF as real files use it: faces with holes (seams and fh), faces out of plane, colours out
// of gamut or given as spectra, nested includes and transforms, every primitive, and a
// furnished floor of thousands of faces. Each loads and solves, with its repairs counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "scenes/builtin.h"
#include "scenes/colour.h"
#include "scenes/mgf_loader.h"
#include "scenes/polygon.h"
#include "tests/test_files.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
constexpr double kPi = 3.14159265358979323846;

std::string Write(const std::string& name, const std::string& text) {
  return testing::WriteTestFile("hrad_mgf_repair_test", name, text);
}

Scene Load(const std::string& text) { return LoadSceneMgf(Write("scene.mgf", text)); }

std::string Point(const Vec3& p) {
  return FormatNumber(p.x) + " " + FormatNumber(p.y) + " " + FormatNumber(p.z);
}
std::string Vertex(const std::string& name, const Vec3& p) {
  return "v " + name + " =\n\tp " + Point(p) + "\n";
}

size_t Warnings(const Scene& scene, const std::string& kind) {
  return testing::CountWarnings(scene, kind);
}

double Luminance(const Rgb& c) {
  return 0.25622489959839356 * c[0] + 0.6781793842034806 * c[1] + 0.06559571619812583 * c[2];
}

// A closed unit box of grey walls around whatever is tested, with a light in its ceiling,
// so that every scene here can be solved.
std::string Box() {
  std::string s = "m wall =\n\trd 0.5\nm lamp =\n\ted 179\n";
  s += Vertex("b0", {-2, -2, -2}) + Vertex("b1", {2, -2, -2}) + Vertex("b2", {2, 2, -2}) +
       Vertex("b3", {-2, 2, -2}) + Vertex("b4", {-2, -2, 2}) + Vertex("b5", {2, -2, 2}) +
       Vertex("b6", {2, 2, 2}) + Vertex("b7", {-2, 2, 2});
  s += "m wall\nf b0 b1 b2 b3\nf b4 b7 b6 b5\nf b0 b4 b5 b1\nf b1 b5 b6 b2\nf b2 b6 b7 b3\n"
       "f b3 b7 b4 b0\n";
  s += Vertex("l0", {-0.5, -0.5, 1.99}) + Vertex("l1", {0.5, -0.5, 1.99}) +
       Vertex("l2", {0.5, 0.5, 1.99}) + Vertex("l3", {-0.5, 0.5, 1.99});
  s += "m lamp\nf l0 l3 l2 l1\nm wall\n";
  return s;
}

void ExpectSolves(const Scene& scene) { testing::ExpectSolvesWithoutGain(scene); }

// The specification's wall with a window: "f v1 v2 v3 v4 v5 v6 v7 v8 v5 v4", the hole the
// other way round.
TEST(MgfRepair, SeamsCutHolesWithoutWarnings) {
  const Scene scene = Load(
      Box() + Vertex("v1", {-1, 0, -1}) + Vertex("v2", {1, 0, -1}) + Vertex("v3", {1, 0, 1}) +
      Vertex("v4", {-1, 0, 1}) + Vertex("v5", {-0.5, 0, 0.5}) + Vertex("v6", {0.5, 0, 0.5}) +
      Vertex("v7", {0.5, 0, -0.5}) + Vertex("v8", {-0.5, 0, -0.5}) +
      "o wall\nf v1 v2 v3 v4 v5 v6 v7 v8 v5 v4\no\n");
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings[0].message;
  const Surface& wall = scene.surfaces.back();
  EXPECT_EQ(wall.name, "wall/0");
  double area = 0;
  for (int p = wall.first_patch; p < wall.first_patch + wall.patch_count; ++p) {
    area += scene.patches[p].Area();
    EXPECT_NEAR(Dot(scene.patches[p].Normal(), {0, -1, 0}), 1, 1e-12);  // right-hand rule
  }
  EXPECT_NEAR(area, 4 - 1, 1e-12);
  ExpectSolves(scene);
}

TEST(MgfRepair, FaceWithHolesEntity) {
  const Scene scene =
      Load(Box() + Vertex("a", {-1, -1, 0}) + Vertex("b", {1, -1, 0}) + Vertex("c", {1, 1, 0}) +
           Vertex("d", {-1, 1, 0}) + Vertex("h1", {-0.5, -0.5, 0}) + Vertex("h2", {0, -0.5, 0}) +
           Vertex("h3", {0, 0, 0}) + Vertex("h4", {-0.5, 0, 0}) + Vertex("k1", {0.2, 0.2, 0}) +
           Vertex("k2", {0.6, 0.2, 0}) + Vertex("k3", {0.4, 0.6, 0}) +
           "o table\nfh a b c d - h4 h3 h2 h1 - k1 k2 k3\no\n");
  EXPECT_TRUE(scene.warnings.empty());
  const Surface& top = scene.surfaces.back();
  double area = 0;
  for (int p = top.first_patch; p < top.first_patch + top.patch_count; ++p) area += scene.patches[p].Area();
  EXPECT_NEAR(area, 4 - 0.25 - 0.08, 1e-12);
  ExpectSolves(scene);
}

TEST(MgfRepair, NonPlanarFacesAreTriangulatedAndCounted) {
  // 0.000705 out of a 0.409 face (the 'ondervoor/10'), and one bent by a tenth.
  const double d = 0.409 / std::sqrt(2.0);
  const Scene scene = Load(Box() + Vertex("p0", {0, 0, 0}) + Vertex("p1", {d, 0, 0}) +
                           Vertex("p2", {d, d, 0.000705 * 2}) + Vertex("p3", {0, d, 0}) +
                           Vertex("q0", {0, 0, 1}) + Vertex("q1", {1, 0, 1}) +
                           Vertex("q2", {1, 1, 1.1}) + Vertex("q3", {0, 1, 1}) +
                           "o ondervoor\nf p0 p1 p2 p3\nf q0 q1 q2 q3\no\n");
  EXPECT_EQ(Warnings(scene, "non-planar"), 2u);
  EXPECT_EQ(scene.warnings.size(), 2u);
  EXPECT_THAT(scene.warnings[0].message, HasSubstr("face 'ondervoor/0': not planar"));
  EXPECT_EQ(scene.surfaces[scene.surfaces.size() - 2].patch_count, 2);
  ExpectSolves(scene);
}

TEST(MgfRepair, OutOfGamutColoursAreDesaturatedAndRdOfOneClamped) {
  // The rd 0.29 in cxy 0.75 0.1, and rd 1.2.
  const Scene scene = Load(Box() + Vertex("p", {0, 0, 0}) + Vertex("q", {1, 0, 0}) +
                           Vertex("r", {0, 1, 0}) + Vertex("s", {1, 1, 0}) +
                           "m purple =\n\tc\n\t\tcxy 0.75 0.1\n\trd 0.29\nf p q r\n"
                           "m white =\n\tc\n\trd 1.2\nf q s r\n");
  EXPECT_EQ(Warnings(scene, "gamut"), 1u);
  EXPECT_EQ(Warnings(scene, "reflectance-clamped"), 1u);
  EXPECT_EQ(scene.warnings.size(), 2u);
  const Material& purple = scene.materials[scene.surfaces[scene.surfaces.size() - 2].material];
  EXPECT_NEAR(Luminance(purple.reflectance), 0.29, 1e-12);
  EXPECT_GT(purple.reflectance[0], purple.reflectance[1]);  // still reddish
  for (double v : purple.reflectance) EXPECT_LT(v, 1);
  const Material& white = scene.materials[scene.surfaces.back().material];
  EXPECT_EQ(white.reflectance, (Rgb{0.999, 0.999, 0.999}));
  ExpectSolves(scene);
}

TEST(MgfRepair, AColouredRdOfOneIsClampedAndDesaturated) {
  // rd 1 in a colour: clamped to 0.999, which only grey reaches.
  const Scene scene = Load(Box() + Vertex("p", {0, 0, 0}) + Vertex("q", {1, 0, 0}) +
                           Vertex("r", {0, 1, 0}) +
                           "m x =\n\tc\n\t\tcxy 0.45 0.35\n\trd 1\nf p q r\n");
  EXPECT_EQ(Warnings(scene, "reflectance-clamped"), 1u);
  EXPECT_EQ(Warnings(scene, "gamut"), 1u);
  const Material& m = scene.materials[scene.surfaces.back().material];
  for (double v : m.reflectance) EXPECT_LT(v, 1);
  EXPECT_NEAR(Luminance(m.reflectance), 0.999, 1e-12);
}

TEST(MgfRepair, AHoleOutsideItsFaceIsWarnedAbout) {
  const Scene scene = Load(Box() + Vertex("a", {0, 0, 0}) + Vertex("b", {1, 0, 0}) +
                           Vertex("c", {1, 1, 0}) + Vertex("d", {0, 1, 0}) +
                           Vertex("e", {1.5, 0, 0}) + Vertex("f", {1.8, 0, 0}) +
                           Vertex("g", {1.8, 0.3, 0}) + "fh a b c d - e f g\n");
  EXPECT_EQ(Warnings(scene, "self-crossing"), 1u);
}

TEST(MgfRepair, SpectralColoursAreConverted) {
  // A 2856 K lamp (warm) and a red spectrum: their chromaticities, not grey.
  const Scene scene = Load(Box() + Vertex("p", {0, 0, 0}) + Vertex("q", {1, 0, 0}) +
                           Vertex("r", {0, 1, 0}) + Vertex("s", {1, 1, 0}) +
                           "m warm =\n\tc\n\t\tcct 2856\n\ted 100\nf p q r\n"
                           "c red =\n\tcspec 400 700 0.05 0.05 0.1 0.8\n"
                           "c mix =\n\tcmix 1 red 1 red\n"
                           "m paint =\n\tc mix\n\trd 0.3\nf q s r\n");
  EXPECT_TRUE(scene.warnings.empty());
  const Material& warm = scene.materials[scene.surfaces[scene.surfaces.size() - 2].material];
  EXPECT_GT(warm.emission[0], warm.emission[2] * 2);
  EXPECT_NEAR(Luminance(warm.emission), 100 / 179.0, 1e-9);
  const Material& paint = scene.materials[scene.surfaces.back().material];
  EXPECT_GT(paint.reflectance[0], 2 * paint.reflectance[2]);
  EXPECT_NEAR(Luminance(paint.reflectance), 0.3, 1e-9);
  // A spectrum with nothing visible leaves the colour as it was, with a warning.
  const Scene dark = Load(Box() + "c ir =\n\tcspec 900 1000 1 1\n");
  EXPECT_EQ(Warnings(dark, "colour"), 1u);
}

TEST(MgfRepair, NestedIncludesAndTransformArrays) {
  // A chair (one seat) included as an array of 3 along x, inside a room rotated a quarter
  // turn, the chair file itself moving its seat up with an xf of its own.
  Write("parts/chair.mgf", Vertex("c0", {0, 0, 0}) + Vertex("c1", {0.4, 0, 0}) +
                               Vertex("c2", {0.4, 0.4, 0}) + Vertex("c3", {0, 0.4, 0}) +
                               "o seat\nxf -t 0 0 0.45\nf c0 c1 c2 c3\nxf\no\n");
  const Scene scene = Load(Box() + "xf -rz 90\n\ti parts/chair.mgf -t -1 0 -1 -a 3 -t 0.5 0 0\nxf\n");
  ASSERT_EQ(scene.surfaces.size(), 7u + 3u);
  EXPECT_TRUE(scene.warnings.empty());
  // Rotated 90 degrees about z: x becomes y.
  std::vector<double> ys;
  for (size_t i = 7; i < scene.surfaces.size(); ++i) {
    EXPECT_NEAR(scene.surfaces[i].vertices[0].z, -0.55, 1e-12);
    EXPECT_NEAR(scene.surfaces[i].vertices[0].x, 0, 1e-12);
    ys.push_back(scene.surfaces[i].vertices[0].y);
  }
  std::sort(ys.begin(), ys.end());
  EXPECT_NEAR(ys[0], -1, 1e-12);
  EXPECT_NEAR(ys[1], -0.5, 1e-12);
  EXPECT_NEAR(ys[2], 0, 1e-12);
  ExpectSolves(scene);
}

TEST(MgfRepair, EveryPrimitiveLoadsAndSolves) {
  std::string s = Box() + Vertex("o1", {-1, -1, -1}) + Vertex("o2", {-1, -1, -0.2}) +
                  Vertex("o3", {1, 1, -1}) + "v up =\n\tp 0 1 -1.5\n\tn 0 0 1\n" +
                  Vertex("t1", {1, -1, -1.9}) + Vertex("t2", {1.5, -1, -1.9}) +
                  Vertex("t3", {1.5, -0.5, -1.9});
  s += "sph o1 0.3\ncyl o2 0.2 o3\ncone o1 0.3 o3 0.1\nring up 0.1 0.3\ntorus up 0.4 0.6\n"
       "prism t1 t2 t3 0.5\n";
  // A torus whose tube meets its axis (rmin 0, which the specification allows) loads too.
  const Scene closed = Load(Box() + "v up =\n\tp 0 1 -1.5\n\tn 0 0 1\ntorus up 0 0.6\n");
  EXPECT_TRUE(closed.warnings.empty()) << closed.warnings[0].message;
  EXPECT_EQ(closed.surfaces.size(), 7u + kMgfCircleSegments * kMgfTubeSegments);
  const Scene scene = Load(s);
  EXPECT_TRUE(scene.warnings.empty()) << scene.warnings[0].message;
  const size_t sph = kMgfCircleSegments * kMgfSphereBands, cyl = kMgfCircleSegments,
               cone = kMgfCircleSegments, ring = kMgfCircleSegments,
               torus = kMgfCircleSegments * kMgfTubeSegments, prism = 3 + 2;
  EXPECT_EQ(scene.surfaces.size(), 7 + sph + cyl + cone + ring + torus + prism);
  // The torus (R 0.5, r 0.1) tessellated: its area just under 4 pi^2 R r, facing out.
  double area = 0;
  for (size_t i = scene.surfaces.size() - prism - torus; i < scene.surfaces.size() - prism; ++i) {
    const Surface& t = scene.surfaces[i];
    for (int p = t.first_patch; p < t.first_patch + t.patch_count; ++p) {
      const Patch& patch = scene.patches[p];
      area += patch.Area();
      const Vec3 c = patch.Point(0.5, 0.5) - Vec3{0, 1, -1.5};
      const Vec3 radial = Normalize(Vec3{c.x, c.y, 0});
      const Vec3 tube_centre = radial * 0.5;
      EXPECT_GT(Dot(patch.Normal(), c - tube_centre), 0);
    }
  }
  const double exact = 4 * kPi * kPi * 0.5 * 0.1;
  EXPECT_LT(area, exact);
  EXPECT_GT(area, 0.95 * exact);
  ExpectSolves(scene);
}

TEST(MgfRepair, DegenerateAndDuplicateFacesAreDropped) {
  const Scene scene = Load(Box() + Vertex("p", {0, 0, 0}) + Vertex("q", {1, 0, 0}) +
                           Vertex("r", {0, 1, 0}) + Vertex("m", {0.5, 0, 0}) +
                           "f p q r\nf p m q\nf p p q\nf q r p\nf p q q r\n");
  EXPECT_EQ(Warnings(scene, "degenerate"), 2u);
  // "f q r p" is "f p q r" from another vertex, "f p q q r" the same once q is taken once.
  EXPECT_EQ(Warnings(scene, "duplicate-face"), 2u);
  EXPECT_EQ(scene.warnings.size(), 4u);
  EXPECT_EQ(scene.surfaces.size(), 7u + 1u);
}

// --- A furnished floor in MGF ------------------------------------------------------------

// `scene` as MGF: each material with its colour as cxy, each surface a face. With `tricky`,
// every 5th parallelogram is written with a hole cut by a seam and a second face filling
// the hole, every 11th with an fh hole and its filler, and every 7th bent out of plane by a
// thousandth of its size (counted in *bent).
std::string ToMgf(const Scene& scene, bool tricky, int* bent, int* holes) {
  std::string s;
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    double rd = 0, ed = 0;
    const Chromaticity rc = FromRgb(m.reflectance, &rd), ec = FromRgb(m.emission, &ed);
    s += "m m" + std::to_string(i) + " =\n\tc\n";
    if (!rc.Neutral()) s += "\t\tcxy " + FormatNumber(rc.x) + " " + FormatNumber(rc.y) + "\n";
    s += "\trd " + FormatNumber(rd) + "\n\tc\n";
    if (!ec.Neutral()) s += "\t\tcxy " + FormatNumber(ec.x) + " " + FormatNumber(ec.y) + "\n";
    s += "\ted " + FormatNumber(ed * 179) + "\n";
  }
  int vertex = 0;
  const auto v = [&](const Vec3& p) {
    const std::string name = "v" + std::to_string(vertex++);
    s += Vertex(name, p);
    return name;
  };
  *bent = *holes = 0;
  for (size_t i = 0; i < scene.surfaces.size(); ++i) {
    const Surface& f = scene.surfaces[i];
    s += "m m" + std::to_string(f.material) + "\n";
    const bool quad = f.patch_count == 1 && scene.patches[f.first_patch].shape == Shape::kParallelogram;
    if (tricky && quad && (i % 5 == 0 || i % 11 == 0)) {
      const Patch& p = scene.patches[f.first_patch];
      const std::string a = v(p.Point(0, 0)), b = v(p.Point(1, 0)), c = v(p.Point(1, 1)),
                        d = v(p.Point(0, 1));
      const std::string h0 = v(p.Point(0.25, 0.25)), h1 = v(p.Point(0.75, 0.25)),
                        h2 = v(p.Point(0.75, 0.75)), h3 = v(p.Point(0.25, 0.75));
      if (i % 5 == 0) {
        s += "f " + a + " " + b + " " + c + " " + d + " " + h0 + " " + h3 + " " + h2 + " " + h1 +
             " " + h0 + " " + d + "\n";
      } else {
        s += "fh " + a + " " + b + " " + c + " " + d + " - " + h0 + " " + h1 + " " + h2 + " " + h3 + "\n";
      }
      s += "f " + h0 + " " + h1 + " " + h2 + " " + h3 + "\n";
      ++*holes;
      continue;
    }
    std::vector<Vec3> vertices = f.vertices;
    if (tricky && quad && i % 7 == 0) {
      const Patch& p = scene.patches[f.first_patch];
      vertices[2] = vertices[2] + p.Normal() * (1e-3 * Diameter(vertices));
      ++*bent;
    }
    std::string line = "f";  // after the vertices' definitions
    for (const Vec3& p : vertices) line += " " + v(p);
    s += line + "\n";
  }
  return s;
}

TEST(MgfRepair, FurnishedFloorRoundTripsExactly) {
  const Scene original = MakeBuiltinScene("office-floor:furnished=1,rooms=1");
  ASSERT_GT(original.surfaces.size(), 5000u);
  int bent = 0, holes = 0;
  const Scene loaded = Load(ToMgf(original, false, &bent, &holes));
  ASSERT_EQ(loaded.surfaces.size(), original.surfaces.size());
  EXPECT_EQ(loaded.patches.size(), original.patches.size());
  EXPECT_NEAR(loaded.TotalArea(), original.TotalArea(), 1e-9 * original.TotalArea());
  // On the fixed mesh (epsilon 1) the two answers agree to rounding.
  SolveOptions o;
  o.epsilon = 1;
  o.convergence = 0.7;
  const auto want = testing::Solve(original, o);
  const auto got = testing::Solve(loaded, o);
  ASSERT_EQ(got.surfaces.size(), want.surfaces.size());
  for (size_t i = 0; i < want.surfaces.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(got.surfaces[i].radiosity[c], want.surfaces[i].radiosity[c],
                  1e-9 * (1 + want.surfaces[i].radiosity[c]))
          << want.surfaces[i].name;
    }
  }
}

TEST(MgfRepair, FurnishedFloorWithHolesAndBentFacesLoadsAndSolves) {
  const Scene original = MakeBuiltinScene("office-floor:furnished=1,rooms=1");
  int bent = 0, holes = 0;
  const Scene loaded = Load(ToMgf(original, true, &bent, &holes));
  EXPECT_GT(holes, 100);
  EXPECT_GT(bent, 100);
  EXPECT_EQ(loaded.surfaces.size(), original.surfaces.size() + holes);
  EXPECT_EQ(Warnings(loaded, "non-planar"), static_cast<size_t>(bent));
  EXPECT_EQ(Warnings(loaded, "degenerate"), 0u);
  EXPECT_EQ(Warnings(loaded, "coplanar-overlap"), Warnings(original, "coplanar-overlap"));
  // Bending a face by 1e-3 of its size adds ~1e-6 of its area.
  EXPECT_NEAR(loaded.TotalArea(), original.TotalArea(), 1e-5 * original.TotalArea());
  // On the fixed mesh (the holes' triangles and fillers make 3x the patches: 16,478).
  SolveOptions o;
  o.epsilon = 1;
  o.convergence = 0.7;
  const auto want = testing::Solve(original, o);
  const auto got = testing::Solve(loaded, o);
  EXPECT_GE(got.stats.convergence, 0.7);
  // Power reaching the surfaces in all: the same light, meshed differently.
  const auto total = [](const testing::Solved& r) {
    double t = 0;
    for (const SurfaceResult& s : r.surfaces) t += s.area * Mean(s.radiosity);
    return t;
  };
  EXPECT_NEAR(total(got), total(want), 0.02 * total(want));
  testing::ExpectNoEnergyGained(got.energy);
}

}  // namespace
}  // namespace hrad
