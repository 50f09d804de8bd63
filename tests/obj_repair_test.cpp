// OBJ as modelling tools export it: quads a little out of plane, T-junctions, faces given
// twice, repeated and collinear vertices, models from millimetres to kilometres. Each loads
// and solves, with its repairs counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "scenes/obj_loader.h"
#include "tests/test_files.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Write(const std::string& name, const std::string& text) {
  return testing::WriteTestFile("hrad_obj_repair_test", name, text);
}

size_t Warnings(const Scene& scene, const std::string& kind) {
  return testing::CountWarnings(scene, kind);
}

std::string V(double x, double y, double z) {
  return "v " + FormatNumber(x) + " " + FormatNumber(y) + " " + FormatNumber(z) + "\n";
}

// A closed box of side `s` with a lamp under its ceiling, in OBJ (vertices 1-8 the box,
// 9-12 the lamp), the lamp's material "lamp" and the walls' "wall" from room.mtl.
std::string Box(double s) {
  std::string t = "mtllib room.mtl\n";
  for (int k = 0; k < 8; ++k) t += V(k & 1 ? s : 0, k & 2 ? s : 0, k & 4 ? s : 0);
  t += V(0.4 * s, 0.4 * s, 0.99 * s) + V(0.6 * s, 0.4 * s, 0.99 * s) + V(0.6 * s, 0.6 * s, 0.99 * s) +
       V(0.4 * s, 0.6 * s, 0.99 * s);
  t += "usemtl wall\nf 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 2 4 8 6\nf 4 3 7 8\nf 3 1 5 7\n";
  t += "usemtl lamp\nf 9 12 11 10\nusemtl wall\n";
  return t;
}

Scene Load(const std::string& obj) {
  Write("room.mtl", "newmtl wall\nKd 0.5 0.5 0.5\nnewmtl lamp\nKd 0 0 0\nKe 10 10 10\n");
  return LoadSceneObj(Write("room.obj", obj));
}

void ExpectSolves(const Scene& scene) { testing::ExpectSolvesWithoutGain(scene); }

TEST(ObjRepair, NearPlanarQuadsFromSinglePrecisionLoadUntouched) {
  // A table top 30 m from the origin whose corner moved by a float's rounding there.
  std::string obj = Box(100) + V(30, 30, 10) + V(31, 30, 10) + V(31, 31, 10.000001) + V(30, 31, 10);
  obj += "f 13 14 15 16\n";
  const Scene scene = Load(obj);
  EXPECT_TRUE(scene.warnings.empty());
  EXPECT_EQ(scene.surfaces.size(), 8u);
  ExpectSolves(scene);
}

TEST(ObjRepair, TJunctionsLoad) {
  // A wall split into a big panel and two small ones beside it: the small ones' shared
  // vertex sits on the big one's edge (a T-junction), as exporters leave them.
  std::string obj = Box(4) + V(1, 1, 0.5) + V(3, 1, 0.5) + V(3, 1, 1.5) + V(1, 1, 1.5) +
                    V(3, 1, 2.5) + V(1, 1, 2.5) + V(2, 1, 1.5) + V(2, 1, 2.5);
  obj += "f 13 14 15 19 16\nf 16 19 20 18\nf 19 15 17 20\n";
  const Scene scene = Load(obj);
  EXPECT_TRUE(scene.warnings.empty());
  EXPECT_EQ(scene.surfaces.size(), 7u + 3u);
  ExpectSolves(scene);
}

TEST(ObjRepair, DuplicateRepeatedAndDegenerateFacesAreCounted) {
  std::string obj = Box(2) + V(0.5, 0.5, 0.5) + V(1.5, 0.5, 0.5) + V(1.5, 1.5, 0.5) +
                    V(0.5, 1.5, 0.5) + V(1, 0.5, 0.5);
  obj += "g shelf\nf 13 14 15 16\n";  // a shelf
  obj += "f 14 15 16 13\n";           // exported twice (from another corner)
  obj += "f 13 16 15 14\n";           // its underside: not a duplicate
  obj += "f 13 17 14\n";              // three points on a line
  obj += "f 13 13 14\n";              // two points
  obj += "f 13 14 14 15 16\n";        // a vertex twice in a row: the shelf once more
  const Scene scene = Load(obj);
  EXPECT_EQ(Warnings(scene, "duplicate-face"), 2u);
  EXPECT_EQ(Warnings(scene, "degenerate"), 2u);
  EXPECT_EQ(scene.warnings.size(), 4u);
  EXPECT_EQ(scene.surfaces.size(), 7u + 2u);
  EXPECT_THAT(scene.warnings[0].message, HasSubstr("room.obj:31: face 'shelf/1' dropped"));
  ExpectSolves(scene);
}

TEST(ObjRepair, ScalesFromMillimetresToKilometresLoadTheSame) {
  // The same furnished box at 1 mm and at 10 km: the same surfaces, patches and repairs
  // (a bent quad: one non-planar warning at every scale).
  for (double s : {1e-3, 1.0, 1e4}) {
    std::string obj = Box(s) + V(0.2 * s, 0.2 * s, 0.3 * s) + V(0.8 * s, 0.2 * s, 0.3 * s) +
                      V(0.8 * s, 0.8 * s, 0.33 * s) + V(0.2 * s, 0.8 * s, 0.3 * s);
    obj += "f 13 14 15 16\n";
    const Scene scene = Load(obj);
    EXPECT_EQ(scene.surfaces.size(), 8u) << s;
    EXPECT_EQ(scene.patches.size(), 9u) << s;  // the bent quad as two triangles
    EXPECT_EQ(Warnings(scene, "non-planar"), 1u) << s;
    EXPECT_EQ(scene.warnings.size(), 1u) << s;
    ExpectSolves(scene);
  }
}

}  // namespace
}  // namespace hrad
