// MGF import: entities, transforms, tessellated primitives and materials as the MGF
// specification defines them, and every kind of bad input a SceneError naming the file, the
// line and the entity.
#include "scenes/mgf_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "scenes/load.h"
#include "tests/test_files.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = 3.14159265358979323846;

std::string TestDir() { return testing::TestDir("hrad_mgf_loader_test"); }

std::string Write(const std::string& name, const std::string& text) {
  return testing::WriteTestFile("hrad_mgf_loader_test", name, text);
}

Scene Load(const std::string& text) { return LoadSceneMgf(Write("scene.mgf", text)); }

SceneError ErrorOf(const std::string& text) {
  try {
    Load(text);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return SceneError({}, "(none)");
}

// The error is in scene.mgf at `line` and says all of `parts`.
void ExpectError(const std::string& text, int line, std::initializer_list<std::string> parts) {
  const SceneError e = ErrorOf(text);
  EXPECT_EQ(fs::path(e.loc().file).filename().string(), "scene.mgf") << e.what();
  EXPECT_EQ(e.loc().line, line) << e.what();
  for (const std::string& part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
}
#define EXPECT_MGF_ERROR(...)    \
  do {                           \
    SCOPED_TRACE("called here"); \
    ExpectError(__VA_ARGS__);    \
  } while (0)

// "v name =" and "p x y z" lines, two per vertex.
std::string Vertex(const std::string& name, const Vec3& p) {
  return "v " + name + " =\n\tp " + FormatNumber(p.x) + " " + FormatNumber(p.y) + " " +
         FormatNumber(p.z) + "\n";
}

// The triangle p (1, 0, 0), q (1, 1, 0), r (1, 0, 1), facing +x.
const std::string kTriangle =
    Vertex("p", {1, 0, 0}) + Vertex("q", {1, 1, 0}) + Vertex("r", {1, 0, 1});
// With s, the other half of the unit square at x = 1: faces that are not duplicates.
const std::string kSquare = kTriangle + Vertex("s", {1, 1, 1});

// How many of the scene's warnings are of `kind`.
size_t Warnings(const Scene& scene, const std::string& kind) {
  return testing::CountWarnings(scene, kind);
}

const Surface& Named(const Scene& scene, const std::string& name) {
  for (const Surface& s : scene.surfaces) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no surface " << name;
  return scene.surfaces.at(0);
}

Vec3 NormalOf(const Scene& scene, const Surface& s) {
  return scene.patches[s.first_patch].Normal();
}

Vec3 Centroid(const Surface& s) {
  Vec3 c;
  for (const Vec3& v : s.vertices) c += v;
  return c / static_cast<double>(s.vertices.size());
}

void ExpectNear(const Vec3& a, const Vec3& b, double tolerance = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(a.z, b.z, tolerance);
}

// Every patch faces away from `centre` (or towards it, `inward`).
void ExpectFacing(const Scene& scene, const Vec3& centre, bool inward) {
  for (const Patch& p : scene.patches) {
    const double d = Dot(p.Normal(), p.Point(0.25, 0.25) - centre);
    EXPECT_TRUE(inward ? d < 0 : d > 0) << scene.surfaces[p.surface].name;
  }
}

// --- Geometry and materials ------------------------------------------------------------

// A 4 x 3 x 2.5 m room facing in, and a 1 m^2 light facing down.
std::string BoxRoom() {
  std::string text = "# a box room\nm white =\n\trd 0.6\nm lamp =\n\ted 1790\n";
  const Vec3 corners[8] = {{0, 0, 0},   {4, 0, 0},   {4, 3, 0},   {0, 3, 0},
                           {0, 0, 2.5}, {4, 0, 2.5}, {4, 3, 2.5}, {0, 3, 2.5}};
  for (int i = 0; i < 8; ++i) text += Vertex("c" + std::to_string(i + 1), corners[i]);
  const Vec3 light[4] = {{1.5, 1, 2.49}, {1.5, 2, 2.49}, {2.5, 2, 2.49}, {2.5, 1, 2.49}};
  for (int i = 0; i < 4; ++i) text += Vertex("l" + std::to_string(i + 1), light[i]);
  return text + R"(o room
	m white
	f c1 c2 c3 c4
	f c5 c8 c7 c6
	f c1 c5 c6 c2
	f c4 c3 c7 c8
	f c1 c4 c8 c5
	f c2 c6 c7 c3
o
o light
	m lamp
	f l1 l2 l3 l4
o
)";
}

TEST(MgfLoader, BoxRoomWithLight) {
  const Scene scene = Load(BoxRoom());
  EXPECT_EQ(scene.name, "scene");
  ASSERT_EQ(scene.surfaces.size(), 7u);
  EXPECT_EQ(scene.patches.size(), 7u);
  EXPECT_DOUBLE_EQ(scene.TotalArea(), 60.0);
  EXPECT_EQ(scene.EmitterCount(), 1);
  EXPECT_EQ(scene.surfaces[0].name, "room/0");
  EXPECT_EQ(scene.surfaces[6].name, "light/0");
  EXPECT_EQ(scene.surfaces[6].loc.line, 41);

  const Material& white = scene.materials[Named(scene, "room/2").material];
  EXPECT_EQ(white.name, "white");
  EXPECT_EQ(white.reflectance, (Rgb{0.6, 0.6, 0.6}));  // uncoloured: grey, exactly
  EXPECT_EQ(white.emission, (Rgb{0, 0, 0}));
  const Material& lamp = scene.materials[Named(scene, "light/0").material];
  EXPECT_EQ(lamp.reflectance, (Rgb{0, 0, 0}));               // MGF's default material is black
  for (double e : lamp.emission) EXPECT_DOUBLE_EQ(e, 10.0);  // 1790 lm/m^2 / 179 lm/W

  for (int i = 0; i < 6; ++i) {
    const Surface& s = scene.surfaces[i];
    EXPECT_GT(Dot(NormalOf(scene, s), Vec3{2, 1.5, 1.25} - Centroid(s)), 0) << s.name;
  }
  ExpectNear(NormalOf(scene, scene.surfaces[6]), {0, 0, -1});
}

TEST(MgfLoader, LoadSceneDispatchesOnExtension) {
  const std::string path = Write("Room.MGF", BoxRoom());
  const Scene scene = LoadScene(path);
  EXPECT_EQ(scene.name, "Room");
  EXPECT_EQ(scene.surfaces.size(), 7u);
}

TEST(MgfLoader, ColourIsConvertedKeepingLuminance) {
  const Scene scene = Load(kSquare + R"(f p q r
m red =
	c
		cxy 0.5 0.35
	rd 0.4
	c
m glow =
	c
		cxy 0.3 0.6
	ed 179
m red
f p r q
m glow
f q s r
)");
  ASSERT_EQ(scene.surfaces.size(), 3u);
  // Luminance weights of the sRGB primaries under an equal-energy white.
  const auto luminance = [](const Rgb& c) {
    return 0.25622489959839356 * c[0] + 0.6781793842034806 * c[1] + 0.06559571619812583 * c[2];
  };
  EXPECT_EQ(scene.materials[scene.surfaces[0].material].name, "(unnamed)");
  const Material& red = scene.materials[scene.surfaces[1].material];
  EXPECT_NEAR(luminance(red.reflectance), 0.4, 1e-12);
  EXPECT_NEAR(red.reflectance[0], 0.9556650246305423, 1e-9);
  EXPECT_NEAR(red.reflectance[1], 0.21476510067114088, 1e-9);
  EXPECT_NEAR(red.reflectance[2], 0.14460641399416918, 1e-9);
  const Material& glow = scene.materials[scene.surfaces[2].material];
  EXPECT_NEAR(luminance(glow.emission), 1.0, 1e-12);
  EXPECT_GT(glow.emission[1], glow.emission[0]);
  EXPECT_GT(glow.emission[1], glow.emission[2]);
}

TEST(MgfLoader, MaterialContexts) {
  const Scene scene = Load(kSquare + R"(m grey =
	rd 0.5
m alias = grey
f p q r
m grey
f p r q
	rd 0.25
f q s r
m grey
f q r s
)");
  ASSERT_EQ(scene.surfaces.size(), 4u);
  const auto material = [&](int i) { return scene.materials[scene.surfaces[i].material]; };
  EXPECT_EQ(material(0).name, "alias");
  EXPECT_EQ(material(0).reflectance[0], 0.5);
  EXPECT_EQ(material(1).name, "grey");
  // A material changed after use is a new hrad material for the surfaces after the change.
  EXPECT_EQ(material(2).name, "grey#2");
  EXPECT_EQ(material(2).reflectance[0], 0.25);
  EXPECT_EQ(material(3).name, "grey#2");
}

TEST(MgfLoader, ObjectNaming) {
  // Six faces through the edge p q, none a duplicate of another.
  std::string tips;
  for (int k = 0; k < 6; ++k) tips += Vertex("t" + std::to_string(k), {2.0 + k, 0, 1});
  const Scene scene = Load(kTriangle + tips + R"(f p q t0
o desk
	f p q t1
	o drawer
		f p q t2
		f p q t3
	o
	f p q t4
o
f p q t5
)");
  std::vector<std::string> names;
  for (const Surface& s : scene.surfaces) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"face/0", "desk/0", "desk/drawer/0", "desk/drawer/1",
                                             "desk/1", "face/1"}));
}

TEST(MgfLoader, LineContinuationAndConcaveFace) {
  const Scene scene =
      Load(Vertex("a", {0, 0, 0}) + Vertex("b", {2, 0, 0}) + Vertex("c", {2, 1, 0}) +
           Vertex("d", {1, 1, 0}) + Vertex("e", {1, 2, 0}) + Vertex("f", {0, 2, 0}) +
           "f a b c \\\n  d e f\n");
  ASSERT_EQ(scene.surfaces.size(), 1u);
  EXPECT_EQ(scene.surfaces[0].vertices.size(), 6u);
  EXPECT_EQ(scene.surfaces[0].patch_count, 4);
  EXPECT_NEAR(scene.TotalArea(), 3.0, 1e-12);
  EXPECT_EQ(scene.surfaces[0].loc.line, 13);
}

// --- Tessellated primitives ------------------------------------------------------------

TEST(MgfLoader, Sphere) {
  const Vec3 centre{1, 2, 3};
  const double r = 0.5;
  const std::string vc = Vertex("vc", centre);
  const Scene scene = Load(vc + "sph vc 0.5\n");
  EXPECT_EQ(scene.surfaces.size(),
            static_cast<size_t>(kMgfCircleSegments * kMgfSphereBands));  // 128
  // Inscribed facets: a little less than the sphere's area (3.2% less at 16 x 8).
  const double area = 4 * kPi * r * r;
  EXPECT_LT(scene.TotalArea(), area);
  EXPECT_GT(scene.TotalArea(), 0.96 * area);
  ExpectFacing(scene, centre, /*inward=*/false);

  const Scene inside = Load(vc + "sph vc -0.5\n");
  EXPECT_NEAR(inside.TotalArea(), scene.TotalArea(), 1e-12);
  ExpectFacing(inside, centre, /*inward=*/true);
}

TEST(MgfLoader, CylinderAndCone) {
  const std::string ends = Vertex("a", {0, 0, 0}) + Vertex("b", {0, 0, 2});
  const Scene cyl = Load(ends + "cyl a 1 b\n");
  ASSERT_EQ(cyl.surfaces.size(), static_cast<size_t>(kMgfCircleSegments));
  EXPECT_EQ(cyl.patches.size(), cyl.surfaces.size());  // rectangles
  const double n = kMgfCircleSegments;
  EXPECT_NEAR(cyl.TotalArea(), 2 * n * std::sin(kPi / n) * 2, 1e-12);
  EXPECT_GT(cyl.TotalArea(), 0.99 * 2 * kPi * 2);
  for (const Patch& p : cyl.patches) {
    const Vec3 q = p.Point(0.5, 0.5);
    EXPECT_GT(Dot(p.Normal(), Vec3{q.x, q.y, 0}), 0);  // away from the axis
    EXPECT_NEAR(p.Normal().z, 0, 1e-12);
  }
  const Scene hollow = Load(ends + "cyl a -1 b\n");
  for (const Patch& p : hollow.patches) {
    const Vec3 q = p.Point(0.5, 0.5);
    EXPECT_LT(Dot(p.Normal(), Vec3{q.x, q.y, 0}), 0);
  }

  const Scene cone = Load(ends + "cone a 1 b 0\n");  // apex at b
  ASSERT_EQ(cone.surfaces.size(), static_cast<size_t>(kMgfCircleSegments));
  for (const Patch& p : cone.patches) {
    EXPECT_EQ(p.shape, Shape::kTriangle);
    const Vec3 q = p.Point(1.0 / 3, 1.0 / 3);
    EXPECT_GT(Dot(p.Normal(), Vec3{q.x, q.y, 0}), 0);
    EXPECT_GT(p.Normal().z, 0);  // up the slope, towards the apex
  }
  const double slant = std::sqrt(1 + 4);
  EXPECT_NEAR(cone.TotalArea(), kPi * slant, 0.03 * kPi * slant);
}

TEST(MgfLoader, RingAndPrism) {
  const std::string centre = "v c =\n\tp 0 0 1\n\tn 0 0 -1\n";
  const Scene disc = Load(centre + "ring c 0 2\n");
  ASSERT_EQ(disc.surfaces.size(), static_cast<size_t>(kMgfCircleSegments));
  for (const Patch& p : disc.patches) ExpectNear(p.Normal(), {0, 0, -1});
  EXPECT_NEAR(disc.TotalArea(), 4 * kPi, 0.03 * 4 * kPi);
  const Scene annulus = Load(centre + "ring c 1 2\n");
  for (const Patch& p : annulus.patches) ExpectNear(p.Normal(), {0, 0, -1});
  EXPECT_NEAR(annulus.TotalArea(), 3 * kPi, 0.03 * 3 * kPi);

  // The unit cube of the MGF prism example: the base faces -z, the solid extends up.
  const std::string base = Vertex("cv0", {0, 0, 0}) + Vertex("cv1", {0, 1, 0}) +
                           Vertex("cv2", {1, 1, 0}) + Vertex("cv3", {1, 0, 0});
  const Scene cube = Load(base + "prism cv0 cv1 cv2 cv3 1\n");
  ASSERT_EQ(cube.surfaces.size(), 6u);
  EXPECT_EQ(cube.patches.size(), 6u);
  EXPECT_NEAR(cube.TotalArea(), 6, 1e-12);
  ExpectFacing(cube, {0.5, 0.5, 0.5}, /*inward=*/false);
  const Scene inverted = Load(base + "prism cv0 cv1 cv2 cv3 -1\n");
  ExpectFacing(inverted, {0.5, 0.5, -0.5}, /*inward=*/true);
}

// --- Transforms ------------------------------------------------------------------------

TEST(MgfLoader, NestedTransformsApplyInnermostFirst) {
  // The inner rotation acts on the object first, then the outer translation.
  const Scene nested = Load(kTriangle + "xf -t 1 0 0\n\txf -rz 90\n\t\tf p q r\n\txf\nxf\n");
  EXPECT_EQ(nested.surfaces[0].vertices[0], (Vec3{1, 1, 0}));
  EXPECT_EQ(nested.surfaces[0].vertices[1], (Vec3{0, 1, 0}));
  ExpectNear(NormalOf(nested, nested.surfaces[0]), {0, 1, 0});
  // Within one xf the arguments act left to right.
  EXPECT_EQ(Load(kTriangle + "xf -rz 90 -t 1 0 0\nf p q r\nxf\n").surfaces[0].vertices[0],
            (Vec3{1, 1, 0}));
  EXPECT_EQ(Load(kTriangle + "xf -t 1 0 0 -rz 90\nf p q r\nxf\n").surfaces[0].vertices[0],
            (Vec3{0, 2, 0}));
  // Transforms end where their xf ends.
  EXPECT_EQ(Load(kTriangle + "xf -t 5 0 0\nxf\nf p q r\n").surfaces[0].vertices[0],
            (Vec3{1, 0, 0}));
}

TEST(MgfLoader, ScaleMirrorRepeatAndArray) {
  const Scene scaled = Load(kTriangle + "xf -s 2 -rx 30\nf p q r\nxf\n");
  EXPECT_NEAR(scaled.TotalArea(), 4 * 0.5, 1e-12);

  // A mirrored face faces the mirror image of its front: +x becomes -x.
  const Scene mirrored = Load(kTriangle + "xf -mx\nf p q r\nxf\n");
  ExpectNear(NormalOf(mirrored, mirrored.surfaces[0]), {-1, 0, 0});
  EXPECT_EQ(mirrored.surfaces[0].vertices[0], (Vec3{-1, 0, 0}));
  const Scene twice = Load(kTriangle + "xf -mx -my\nf p q r\nxf\n");  // a rotation
  ExpectNear(NormalOf(twice, twice.surfaces[0]), {-1, 0, 0});
  const Vec3 vc{0, 0, 0};
  ExpectFacing(Load(Vertex("vc", vc) + "xf -mz\nsph vc 1\nxf\n"), vc, /*inward=*/false);

  EXPECT_EQ(Load(kTriangle + "xf -i 3 -t 1 0 0\nf p q r\nxf\n").surfaces[0].vertices[0],
            (Vec3{4, 0, 0}));
  const Scene array = Load(kTriangle + "xf -t 0 0 1 -a 3 -t 2 0 0 -a 2 -t 0 5 0\nf p q r\nxf\n");
  ASSERT_EQ(array.surfaces.size(), 6u);
  std::vector<std::array<double, 3>> firsts;
  for (const Surface& s : array.surfaces) {
    firsts.push_back({s.vertices[0].x, s.vertices[0].y, s.vertices[0].z});
  }
  std::sort(firsts.begin(), firsts.end());
  EXPECT_EQ(firsts, (std::vector<std::array<double, 3>>{
                        {1, 0, 1}, {1, 5, 1}, {3, 0, 1}, {3, 5, 1}, {5, 0, 1}, {5, 5, 1}}));
}

TEST(MgfLoader, IncludeWithTransform) {
  Write("parts/leg.mgf", kTriangle + "f p q r\ni more.mgf\n");
  Write("parts/more.mgf", "f q r p\n");  // relative to the file that includes it
  const Scene scene = Load("o table\n\ti parts/leg.mgf -t 0 0 5\n\tf p q r\no\n");
  // The first two faces coincide (the second is the first from another vertex): the second
  // is dropped as a duplicate, with a warning that names its file.
  ASSERT_EQ(scene.surfaces.size(), 2u);
  EXPECT_EQ(scene.surfaces[0].vertices[0], (Vec3{1, 0, 5}));
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_EQ(scene.warnings[0].kind, "duplicate-face");
  EXPECT_THAT(scene.warnings[0].message, HasSubstr("more.mgf:1:1: face 'table/1' dropped"));
  EXPECT_EQ(scene.surfaces[1].vertices[0], (Vec3{1, 0, 0}));  // the vertices stay defined
  EXPECT_EQ(scene.surfaces[1].name, "table/2");
}

// --- Errors ----------------------------------------------------------------------------

TEST(MgfLoader, UndefinedVertex) {
  EXPECT_MGF_ERROR(kTriangle + "f p q zz\n", 7, {"scene.mgf:7:7: f: undefined vertex 'zz'"});
  EXPECT_MGF_ERROR(kTriangle + "sph nowhere 1\n", 7, {"sph: undefined vertex 'nowhere'"});
  EXPECT_MGF_ERROR("v x\n", 1, {"v: undefined vertex 'x'"});
  EXPECT_MGF_ERROR("m x\n", 1, {"m: undefined material 'x'"});
  EXPECT_MGF_ERROR("c x = y\n", 1, {"c: undefined colour 'y'"});
}

TEST(MgfLoader, UnknownEntitiesAndIesAreSkippedWithAWarning) {
  // As the reference parser does: an entity it does not know is skipped, with a warning.
  const Scene scene = Load(kTriangle + "fc p q r\nf p q r\nies lamp.ies -m 2\n");
  EXPECT_EQ(scene.surfaces.size(), 1u);
  ASSERT_EQ(Warnings(scene, "skipped-entity"), 2u);
  EXPECT_THAT(scene.warnings[0].message, HasSubstr("scene.mgf:7:1: unknown entity 'fc' skipped"));
  EXPECT_THAT(scene.warnings[1].message, HasSubstr("scene.mgf:9:1: 'ies' skipped"));
}

TEST(MgfLoader, BadTransform) {
  EXPECT_MGF_ERROR(kTriangle + "xf -q 1\n", 7, {"xf: unknown transform argument '-q'"});
  EXPECT_MGF_ERROR(kTriangle + "xf -t 1 2\n", 7, {"xf: '-t' needs 3 numbers"});
  EXPECT_MGF_ERROR(kTriangle + "xf -rx abc\n", 7, {"xf: 'abc' is not a number"});
  EXPECT_MGF_ERROR(kTriangle + "xf -s 0\n", 7, {"xf: the scale factor must not be zero"});
  EXPECT_MGF_ERROR(kTriangle + "xf -a 0 -t 1 0 0\n", 7, {"-a needs a count >= 1"});
  EXPECT_MGF_ERROR(kTriangle + "xf -a 1000 -a 1000 -t 1 0 0\n", 7, {"more than 100000 copies"});
}

// The bounds are an option (the fuzz target loads with lower ones): the same nested arrays
// load under the defaults and are refused, located, under lower bounds.
TEST(MgfLoader, CopyBoundsAreAnOption) {
  const std::string text = kTriangle + "xf -a 20 -t 2 0 0\nxf -a 20 -t 0 0 2\nf p q r\nxf\nxf\n";
  EXPECT_EQ(Load(text).surfaces.size(), 400u);
  const std::string path = Write("bounded.mgf", text);
  try {
    LoadSceneMgf(path, MgfLimits{100, 1000000, 50000});
    ADD_FAILURE() << "400 copies loaded under a bound of 100";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bounded.mgf:8:1: xf: xf arrays make more than 100 copies"));
  }
  try {
    LoadSceneMgf(path, MgfLimits{1000, 1000000, 300});
    ADD_FAILURE() << "400 surfaces loaded under a bound of 300";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("would make more than 300 surfaces"));
  }
}

TEST(MgfLoader, UnbalancedTransform) {
  EXPECT_MGF_ERROR(kTriangle + "xf -t 1 0 0\nf p q r\nxf\nxf\n", 10,
                   {"xf: ends a transform, but none is open in this file"});
  EXPECT_MGF_ERROR(kTriangle + "xf -t 1 0 0\nf p q r\n", 7, {"xf: not ended in this file"});
  // An included file may not end the transforms of the file that includes it.
  Write("closer.mgf", "xf\n");
  const SceneError e = ErrorOf("xf -t 1 0 0\ni closer.mgf\nxf\n");
  EXPECT_THAT(e.what(), HasSubstr("closer.mgf:1:1: xf: ends a transform, but none is open"));
  EXPECT_MGF_ERROR("o\n", 1, {"o: ends an object, but none is open"});
}

TEST(MgfLoader, BadMaterialValues) {
  EXPECT_MGF_ERROR(kTriangle + "m dark =\n\trd -0.2\nf p q r\n", 9,
                   {"surface 'face/0': material 'dark': reflectance must be in [0, 1), got -0.2 "
                    "(red) (from rd -0.2 at ",
                    "scene.mgf:8:5)"});
  EXPECT_MGF_ERROR(kTriangle + "m bright =\n\trd abc\n", 8, {"rd: 'abc' is not a number"});
  EXPECT_MGF_ERROR(kTriangle + "m bright =\n\trd 0.5 0.5\n", 8,
                   {"rd: wrong number of arguments: got 2, expected 'rd value'"});
  EXPECT_MGF_ERROR(kTriangle + "m lamp =\n\ted -5\nf p q r\n", 9,
                   {"emission must be finite and >= 0", "(from ed -5 lm/m^2 / 179 lm/W at"});
  EXPECT_MGF_ERROR("c\ncxy 0.8 0.5\n", 2, {"cxy: chromaticity must have"});
  EXPECT_MGF_ERROR("m x =\nsides 3\n", 2, {"sides: must be 1 or 2"});
}

TEST(MgfLoader, BadGeometry) {
  EXPECT_MGF_ERROR(kTriangle + "cyl p 1\n", 7,
                   {"cyl: wrong number of arguments: got 2, expected 'cyl v1 radius v2'"});
  EXPECT_MGF_ERROR(kTriangle + "sph p 0\n", 7, {"sph: the radius must not be zero"});
  EXPECT_MGF_ERROR(kTriangle + "cone p 1 q -1\n", 7, {"cone: the radii must have the same sign"});
  EXPECT_MGF_ERROR(kTriangle + "cyl p 1 p\n", 7, {"cyl: the axis has zero length"});
  EXPECT_MGF_ERROR(kTriangle + "ring p 0 1\n", 7, {"ring: vertex 'p' has no normal"});
  EXPECT_MGF_ERROR(kTriangle + "prism p q r 0\n", 7, {"prism: the length must not be zero"});
  EXPECT_MGF_ERROR(kTriangle + "f p q\n", 7,
                   {"f: wrong number of arguments: got 2, expected 'f v1 v2 v3 ...'"});
  EXPECT_MGF_ERROR(kTriangle + "fh p q r - p q\n", 7, {"fh: a contour needs at least 3 vertices"});
  EXPECT_MGF_ERROR(kTriangle + "torus p 1 2\n", 7, {"torus: vertex 'p' has no normal"});
  EXPECT_MGF_ERROR("v a =\n\tp 0 0 x\n", 2, {"scene.mgf:2:8: p: 'x' is not a number"});
  EXPECT_MGF_ERROR("v a =\n\tp 0 0\n", 2, {"p: wrong number of arguments"});
  EXPECT_MGF_ERROR("# nothing\n", 0, {"has no surfaces"});
}

TEST(MgfLoader, BadInclude) {
  EXPECT_MGF_ERROR("# top\ni parts/nope.mgf\n", 2,
                   {"scene.mgf:2:3: cannot open included file 'parts/nope.mgf': no such file"});
  Write("self.mgf", "i self.mgf\n");
  const SceneError e = ErrorOf("i self.mgf\n");
  EXPECT_THAT(e.what(), HasSubstr("i: includes nest deeper than 16 files"));
  EXPECT_THAT(e.loc().file, HasSubstr("self.mgf"));
}

// User input never crashes or hangs the reader: mangled files load or give a SceneError.
TEST(MgfLoader, MangledInputGivesSceneErrors) {
  const std::string good = BoxRoom() +
                           "xf -t 1 0 0 -a 2 -rz 45\nsph c1 0.3\ncyl c1 0.1 c5\n"
                           "cone c2 0.2 c6 0\nxf\nv n =\n\tp 1 1 1\n\tn 0 1 0\n"
                           "ring n 0.1 0.2\nprism l1 l2 l3 l4 0.1\n";
  ASSERT_NO_THROW(Load(good));
  std::mt19937 random(12345);
  const std::string alphabet = " \n\\-=.0123456789aefxyz#";
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = good;
    for (int edit = 0; edit < 4; ++edit) {
      const size_t at = random() % text.size();
      switch (random() % 3) {
        case 0:
          text[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          text.erase(at, 1 + random() % 8);
          break;
        default:
          text.insert(at, text.substr(random() % text.size(), 1 + random() % 12));
      }
    }
    try {
      Load(text);
    } catch (const SceneError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 100);
}

}  // namespace
}  // namespace hrad
