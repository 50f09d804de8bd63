// OBJ + MTL import: geometry, materials and names as written, and every kind of bad input a
// SceneError naming the file, the line and the problem.
#include "scenes/obj_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "scenes/load.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Each test writes its files to a directory of its own, so tests may run in parallel.
std::string TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_obj_loader_test" / info->name();
  fs::create_directories(dir);
  return dir.string();
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = TestDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

SceneError ErrorOf(const std::string& path) {
  try {
    LoadSceneObj(path);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << path;
  return SceneError({}, "(none)");
}

// The error for `obj` (with `mtl` as room.mtl) is at `line` of its file and says `parts`.
void ExpectError(const std::string& obj, const std::string& mtl, const std::string& file, int line,
                 std::initializer_list<std::string> parts) {
  if (!mtl.empty()) Write("room.mtl", mtl);
  const std::string path = Write("room.obj", obj);
  const SceneError e = ErrorOf(path);
  EXPECT_EQ(fs::path(e.loc().file).filename().string(), file) << e.what();
  EXPECT_EQ(e.loc().line, line) << e.what();
  for (const std::string& part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
}
#define EXPECT_OBJ_ERROR(...)    \
  do {                           \
    SCOPED_TRACE("called here"); \
    ExpectError(__VA_ARGS__);    \
  } while (0)

const Surface& Named(const Scene& scene, const std::string& name) {
  for (const Surface& s : scene.surfaces) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no surface " << name;
  return scene.surfaces.at(0);
}

const Material& MaterialOf(const Scene& scene, const std::string& surface) {
  return scene.materials[Named(scene, surface).material];
}

double Area(const Scene& scene, const Surface& s) {
  double area = 0;
  for (int i = 0; i < s.patch_count; ++i) area += scene.patches[s.first_patch + i].Area();
  return area;
}

// A 4 x 3 x 2.5 m room, every wall facing in, and a 1 m^2 ceiling light facing down.
const char* kRoomObj = R"(# box room
mtllib room.mtl
v 0 0 0
v 4 0 0
v 4 3 0
v 0 3 0
v 0 0 2.5
v 4 0 2.5
v 4 3 2.5
v 0 3 2.5
v 1.5 1 2.49
v 1.5 2 2.49
v 2.5 2 2.49
v 2.5 1 2.49
o room
usemtl white
f 1 2 3 4
f 5 8 7 6
f 1 5 6 2
f 4 3 7 8
f 1 4 8 5
f 2 6 7 3
o lamp
usemtl light
f 9 10 11 12
)";

const char* kRoomMtl = R"(newmtl white
Kd 0.7 0.6 0.5
newmtl light
Kd 0 0 0
Ke 10 9 8
)";

TEST(ObjLoader, BoxRoomWithLight) {
  Write("room.mtl", kRoomMtl);
  const Scene scene = LoadSceneObj(Write("room.obj", kRoomObj));
  EXPECT_EQ(scene.name, "room");
  ASSERT_EQ(scene.surfaces.size(), 7u);
  EXPECT_EQ(scene.patches.size(), 7u);  // all rectangles: one parallelogram each
  EXPECT_DOUBLE_EQ(scene.TotalArea(), 60.0);
  EXPECT_EQ(scene.EmitterCount(), 1);
  EXPECT_EQ(scene.surfaces[0].name, "room/0");
  EXPECT_EQ(scene.surfaces[5].name, "room/5");
  EXPECT_EQ(scene.surfaces[6].name, "lamp/0");
  EXPECT_EQ(scene.surfaces[6].loc.line, 25);
  EXPECT_DOUBLE_EQ(Area(scene, Named(scene, "room/0")), 12.0);

  const Material& white = MaterialOf(scene, "room/3");
  EXPECT_EQ(white.name, "white");
  EXPECT_EQ(white.reflectance, (Rgb{0.7, 0.6, 0.5}));
  EXPECT_EQ(white.emission, (Rgb{0, 0, 0}));
  const Material& light = MaterialOf(scene, "lamp/0");
  EXPECT_EQ(light.reflectance, (Rgb{0, 0, 0}));
  EXPECT_EQ(light.emission, (Rgb{10, 9, 8}));

  // Normals as the vertex order gives them: every wall faces the middle of the room.
  const Vec3 middle{2, 1.5, 1.25};
  for (int i = 0; i < 6; ++i) {
    const Patch& p = scene.patches[scene.surfaces[i].first_patch];
    EXPECT_GT(Dot(p.Normal(), middle - p.Point(0.5, 0.5)), 0) << scene.surfaces[i].name;
  }
  const Vec3 down = scene.patches[scene.surfaces[6].first_patch].Normal();
  EXPECT_NEAR(down.z, -1.0, 1e-12);
  EXPECT_EQ(Named(scene, "room/0").vertices[2], (Vec3{4, 3, 0}));  // as given, in order
}

TEST(ObjLoader, LoadSceneDispatchesOnExtension) {
  Write("room.mtl", kRoomMtl);
  const std::string upper = Write("ROOM.OBJ", kRoomObj);
  EXPECT_EQ(LoadScene(upper).surfaces.size(), 7u);
  EXPECT_EQ(LoadScene(upper).name, "ROOM");
  try {
    LoadScene(TestDir() + "/missing.obj");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open scene file: no such file"));
  }
}

TEST(ObjLoader, MaterialMapping) {
  Write("a.mtl", R"(newmtl grey
Kd 0.25
newmtl warm  # an inline comment
Kd 0.8 0.4 0.2
Ke 1 0.5 0
)");
  Write("b.mtl", R"(newmtl grey
Kd 0.9 0.9 0.9
newmtl cold
Kd 0.1 0.2 0.3
)");
  const Scene scene = LoadSceneObj(Write("m.obj", R"(mtllib a.mtl b.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
f 1 2 3
usemtl grey
f 1 3 4
usemtl warm
f 1 2 4
usemtl cold
f 2 3 4
)"));
  ASSERT_EQ(scene.surfaces.size(), 4u);
  // Before any usemtl: the default grey.
  EXPECT_EQ(MaterialOf(scene, "face/0").name, "default");
  EXPECT_EQ(MaterialOf(scene, "face/0").reflectance, (Rgb{0.5, 0.5, 0.5}));
  // "Kd r" is r r r; the first library to define a name wins.
  EXPECT_EQ(MaterialOf(scene, "face/1").reflectance, (Rgb{0.25, 0.25, 0.25}));
  EXPECT_EQ(MaterialOf(scene, "face/2").name, "warm");
  EXPECT_EQ(MaterialOf(scene, "face/2").reflectance, (Rgb{0.8, 0.4, 0.2}));
  EXPECT_EQ(MaterialOf(scene, "face/2").emission, (Rgb{1, 0.5, 0}));
  EXPECT_EQ(MaterialOf(scene, "face/3").reflectance, (Rgb{0.1, 0.2, 0.3}));
  EXPECT_EQ(scene.materials.size(), 4u);  // only the materials in use
}

TEST(ObjLoader, GroupNaming) {
  // Eight faces through the edge 1 2, none a duplicate of another.
  const Scene scene = LoadSceneObj(Write("g.obj", R"(v 0 0 0
v 1 0 0
v 0 1 0
v 0 1 1
v 0 1 2
v 0 1 3
v 0 1 4
v 0 1 5
v 0 1 6
v 0 1 7
f 1 2 3
o desk
f 1 2 4
g top
f 1 2 5
f 1 2 6
g legs
f 1 2 7
g top
f 1 2 8
g
f 1 2 9
o chair back
f 1 2 10
)"));
  std::vector<std::string> names;
  for (const Surface& s : scene.surfaces) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"face/0", "desk/0", "top/0", "top/1", "legs/0",
                                             "top/2", "desk/1", "chair back/0"}));
}

TEST(ObjLoader, ConcaveFaceIsSplitIntoTriangles) {
  // An L-shaped hexagon, 2 x 2 less a 1 x 1 corner.
  const Scene scene = LoadSceneObj(Write("l.obj", R"(v 0 0 0
v 2 0 0
v 2 1 0
v 1 1 0
v 1 2 0
v 0 2 0
f 1 2 3 4 5 6
)"));
  ASSERT_EQ(scene.surfaces.size(), 1u);
  EXPECT_EQ(scene.surfaces[0].patch_count, 4);
  EXPECT_EQ(scene.surfaces[0].vertices.size(), 6u);
  EXPECT_NEAR(scene.TotalArea(), 3.0, 1e-12);
  for (const Patch& p : scene.patches) {
    EXPECT_EQ(p.shape, Shape::kTriangle);
    EXPECT_NEAR(p.Normal().z, 1.0, 1e-12);
  }
}

TEST(ObjLoader, IndexFormsAndLineEndings) {
  // Relative indices, v/vt/vn forms, CRLF and a lone CR ending lines, inline comments.
  const Scene scene =
      LoadSceneObj(Write("forms.obj",
                         "v 0 0 0\r\nv 1 0 0\rv 1 1 0 # corner\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                         "f -4/1/1 -3//1 -2/1 # a comment\nf 1/1/1 3/1/1 4/1/1\n"));
  ASSERT_EQ(scene.surfaces.size(), 2u);
  EXPECT_EQ(scene.surfaces[0].vertices[2], (Vec3{1, 1, 0}));
  EXPECT_EQ(scene.surfaces[1].vertices[2], (Vec3{0, 1, 0}));
  EXPECT_EQ(scene.surfaces[1].loc.line, 8);
  EXPECT_NEAR(scene.TotalArea(), 1.0, 1e-12);
}

// --- Errors ----------------------------------------------------------------------------

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjLoader, BadFaceIndex) {
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "o desk\nf 1 2 9\n", "", "room.obj", 5,
                   {"surface 'desk/0': vertex index 9 is out of range: the file has 3 vertices"});
  EXPECT_EQ(ErrorOf(TestDir() + "/room.obj").loc().column, 7);
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "f 1 -4 2\n", "", "room.obj", 4,
                   {"relative vertex index -4 is out of range: 3 vertices precede this face"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "f 0 1 2\n", "", "room.obj", 4,
                   {"vertex index 0 is invalid"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "f 1 2 x\n", "", "room.obj", 4,
                   {"'x' is not a vertex reference"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "f 1 2 3/0\n", "", "room.obj", 4,
                   {"'3/0' is not a vertex reference"});
}

TEST(ObjLoader, TwoVertexFace) {
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "g edge\nf 1 2\n", "", "room.obj", 5,
                   {"room.obj:5: surface 'edge/0': a polygon needs at least 3 vertices, got 2"});
}

TEST(ObjLoader, NonNumericCoordinate) {
  EXPECT_OBJ_ERROR("v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n", "", "room.obj", 2,
                   {"room.obj:2:5: vertex 2: 'abc' is not a number"});
  EXPECT_OBJ_ERROR("v 0 0 0\nv 1 1.5x 0\n", "", "room.obj", 2, {"'1.5x' is not a number"});
  EXPECT_OBJ_ERROR("v 0 0 1e999\n", "", "room.obj", 1, {"'1e999' is not a finite number"});
  EXPECT_OBJ_ERROR("v 0 0 nan\n", "", "room.obj", 1, {"'nan' is not a finite number"});
  EXPECT_OBJ_ERROR("v 0 0\n", "", "room.obj", 1, {"v needs 3 coordinates x y z"});
}

TEST(ObjLoader, ReflectanceOfOneOrMoreIsClampedWithAWarning) {
  Write("room.mtl", "# wood\nnewmtl wood\nKd 1.2 0.5 1\n");
  const Scene scene = LoadSceneObj(Write(
      "room.obj", "mtllib room.mtl\n" + std::string(kTriangle) + "o desk\nusemtl wood\nf 1 2 3\n"));
  EXPECT_EQ(MaterialOf(scene, "desk/0").reflectance, (Rgb{0.999, 0.5, 0.999}));
  ASSERT_EQ(scene.warnings.size(), 2u);
  EXPECT_EQ(scene.warnings[0].kind, "reflectance-clamped");
  EXPECT_THAT(scene.warnings[0].message,
              HasSubstr("room.mtl:3:4: material 'wood': Kd 1.2 clamped to 0.999"));
  EXPECT_THAT(scene.warnings[1].message, HasSubstr("room.mtl:3:12: material 'wood': Kd 1 clamped"));
  // Below 0 is no reflectance at all: an error.
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "mtllib room.mtl\nusemtl wood\nf 1 2 3\n",
                   "newmtl wood\nKd 0.5 -0.1 0.5\n", "room.obj", 6, {"got -0.1 (green)", "room.mtl:2:8"});
}

TEST(ObjLoader, NegativeEmission) {
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "mtllib room.mtl\nusemtl lamp\nf 1 2 3\n",
                   "newmtl lamp\nKd 0 0 0\nKe 5 5 -1\n", "room.obj", 6,
                   {"surface 'face/0': material 'lamp': emission must be finite and >= 0, got -1 "
                    "(blue)",
                    "room.mtl:3:8"});
}

TEST(ObjLoader, MalformedMtl) {
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "mtllib room.mtl\n", "newmtl a\nKd 0.5 0.5\n",
                   "room.mtl", 2, {"material 'a': Kd needs 1 or 3 numbers (r [g b]), got 2"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "mtllib room.mtl\n", "newmtl a\nKe 1 one 1\n",
                   "room.mtl", 2, {"material 'a': Ke: 'one' is not a number"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "mtllib room.mtl\n", "newmtl a\nKd spectral x.rfl\n",
                   "room.mtl", 2, {"Kd spectral is not supported"});
}

TEST(ObjLoader, MissingMtl) {
  EXPECT_OBJ_ERROR("# no library\nmtllib nowhere.mtl\n" + std::string(kTriangle) + "f 1 2 3\n", "",
                   "room.obj", 2,
                   {"room.obj:2:8: cannot open material library 'nowhere.mtl': no such file"});
}

TEST(ObjLoader, UnknownMaterial) {
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "mtllib room.mtl\nusemtl gold\nf 1 2 3\n",
                   "newmtl wood\n", "room.obj", 5,
                   {"surface 'face/0': unknown material 'gold' (not defined in room.mtl)"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "usemtl gold\nf 1 2 3\n", "", "room.obj", 4,
                   {"unknown material 'gold' (no mtllib names a material library)"});
}

TEST(ObjLoader, NonPlanarFaceIsTriangulatedWithAWarning) {
  const Scene scene = LoadSceneObj(
      Write("room.obj", "v 0 0 0\nv 2 0 0\nv 2 2 0.5\nv 0 2 0\no slab\nf 1 2 3 4\n"));
  ASSERT_EQ(scene.surfaces.size(), 1u);
  EXPECT_EQ(scene.surfaces[0].name, "slab/0");
  EXPECT_EQ(scene.surfaces[0].patch_count, 2);
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_EQ(scene.warnings[0].kind, "non-planar");
  EXPECT_THAT(scene.warnings[0].message, HasSubstr("room.obj:6: face 'slab/0': not planar"));
  // Its two triangles are those of the quad's vertices: the area is theirs.
  const double a1 = 0.5 * Length(Cross(Vec3{2, 0, 0}, Vec3{2, 2, 0.5}));
  const double a2 = 0.5 * Length(Cross(Vec3{2, 2, 0.5}, Vec3{0, 2, 0}));
  const double b1 = 0.5 * Length(Cross(Vec3{2, 0, 0} - Vec3{0, 2, 0}, Vec3{2, 2, 0.5} - Vec3{0, 2, 0}));
  const double b2 = 0.5 * Length(Cross(Vec3{2, 0, 0}, Vec3{0, 2, 0}));
  EXPECT_TRUE(std::fabs(scene.TotalArea() - (a1 + a2)) < 1e-12 ||
              std::fabs(scene.TotalArea() - (b1 + b2)) < 1e-12)
      << scene.TotalArea();
}

TEST(ObjLoader, OtherBadInput) {
  EXPECT_OBJ_ERROR(kTriangle, "", "room.obj", 0, {"scene 'room' has no surfaces"});
  // A face whose only other faces have no area leaves nothing to solve.
  EXPECT_OBJ_ERROR("v 0 0 0\nv 0 0 0\nv 1 0 0\nf 1 2 3\n", "", "room.obj", 0,
                   {"scene 'room' has no surfaces"});
  EXPECT_OBJ_ERROR("cstype bspline\n", "", "room.obj", 1, {"free-form geometry"});
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "usemtl\n", "", "room.obj", 4,
                   {"usemtl needs a material name"});
  EXPECT_OBJ_ERROR(std::string("v 0 0 0\nv 1\0 0 0\n", 18), "", "room.obj", 2,
                   {"a NUL byte: not a text file"});
  // What only tinyobjloader checks (here a line element, which adds no surface).
  EXPECT_OBJ_ERROR(std::string(kTriangle) + "l 0 1\nf 1 2 3\n", "", "room.obj", 4,
                   {"cannot read OBJ: Failed parse `l' line"});
  const SceneError e = ErrorOf(TestDir());
  EXPECT_THAT(e.what(), HasSubstr("is a directory"));
}

TEST(ObjLoader, ByteOrderMark) {
  const Scene scene =
      LoadSceneObj(Write("bom.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_EQ(scene.surfaces.at(0).vertices[0], (Vec3{0, 0, 0}));
}

// User input never crashes the reader (nor trips its cross-check with tinyobjloader):
// mangled files load or give a SceneError.
TEST(ObjLoader, MangledInputGivesSceneErrors) {
  std::mt19937 random(2024);
  const std::string alphabet = " \n\r\t/-.#0123456789efvgo";
  const auto mangle = [&](std::string text) {
    for (int edit = 0; edit < 3; ++edit) {
      const size_t at = random() % text.size();
      switch (random() % 3) {
        case 0:
          text[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          text.erase(at, 1 + random() % 6);
          break;
        default:
          text.insert(at, text.substr(random() % text.size(), 1 + random() % 10));
      }
    }
    return text;
  };
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Write("room.mtl", trial % 2 ? mangle(kRoomMtl) : kRoomMtl);
    const std::string path = Write("room.obj", trial % 2 ? kRoomObj : mangle(kRoomObj));
    try {
      LoadSceneObj(path);
    } catch (const SceneError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 50);
}

}  // namespace
}  // namespace hrad
