// Every kind of bad scene input gives a SceneError naming the file, line and column, the
// item and the problem; none crashes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "scenes/scene_json.h"

namespace hrad {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

SceneError ErrorOf(const std::string& text) {
  try {
    ParseSceneJson(text, "bad.json");
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return SceneError({}, "(none)");
}

// The error is located in bad.json at `line` (and some column) and says all of `parts`.
void ExpectError(const std::string& text, int line, std::initializer_list<std::string> parts) {
  const SceneError e = ErrorOf(text);
  EXPECT_EQ(e.loc().file, "bad.json") << e.what();
  EXPECT_EQ(e.loc().line, line) << e.what();
  EXPECT_GT(e.loc().column, 0) << e.what();
  EXPECT_THAT(e.what(), StartsWith("bad.json:" + std::to_string(line) + ":"));
  for (const std::string& part : parts) EXPECT_THAT(e.what(), HasSubstr(part));
}
#define EXPECT_SCENE_ERROR(...)  \
  do {                           \
    SCOPED_TRACE("called here"); \
    ExpectError(__VA_ARGS__);    \
  } while (0)

// A valid scene with `surface` (one or more lines) added as its second surface, at line 6.
std::string WithSurface(const std::string& surface) {
  return R"({"materials": {
  "grey": {"reflectance": [0.5, 0.5, 0.5]},
  "lamp": {"emission": [1, 1, 1]}},
 "surfaces": [
  {"name": "ok", "material": "grey", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]},
)" + surface +
         "\n]}";
}

// A valid scene with `materials` (lines 2 onwards) as its materials.
std::string WithMaterials(const std::string& materials) {
  return "{\"materials\": {\n" + materials + R"(},
 "surfaces": [{"name": "s", "material": "grey", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]})";
}

// A valid scene with `extra` (starting at line 3) added at its top level.
std::string WithTopLevel(const std::string& extra) {
  return R"({"materials": {"grey": {"reflectance": [0.5, 0.5, 0.5]}},
 "surfaces": [{"name": "s", "material": "grey", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}],
)" + extra +
         "}";
}

const std::string kSquare = R"("vertices": [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]])";

// --- Unknown keys --------------------------------------------------------------------

TEST(SceneErrors, UnknownKeyAtTopLevel) {
  EXPECT_SCENE_ERROR(WithTopLevel(R"("colour": "red")"), 3,
                     {"unknown key 'colour' at the top level", "expected name, materials"});
}

TEST(SceneErrors, UnknownKeyInSurface) {
  const std::string line =
      R"(  {"name": "x", "material": "grey", "colour": "red", )" + kSquare + "}";
  EXPECT_SCENE_ERROR(WithSurface(line), 6, {"unknown key 'colour' in surface 'x'"});
  EXPECT_EQ(ErrorOf(WithSurface(line)).loc().column, static_cast<int>(line.find("\"colour\"")) + 1);
}

TEST(SceneErrors, UnknownKeyInMaterial) {
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": {"reflectance": [0.5, 0.5, 0.5],
     "colour": [1, 0, 0]})"),
                     3,
                     {"unknown key 'colour' in material 'grey'", "expected reflectance, emission"});
}

TEST(SceneErrors, UnknownKeyInPointLight) {
  EXPECT_SCENE_ERROR(WithTopLevel(R"("point_lights": [
  {"name": "bulb", "position": [0, 0, 1], "power": [1, 1, 1], "colour": 2}])"),
                     4, {"unknown key 'colour' in point light 'bulb'"});
}

TEST(SceneErrors, UnknownKeyInCamera) {
  EXPECT_SCENE_ERROR(WithTopLevel(R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0],
  "zoom": 2})"),
                     4, {"unknown key 'zoom' in the camera"});
}

// --- Names and references --------------------------------------------------------------

TEST(SceneErrors, UnknownMaterial) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "gold", )" + kSquare + "}"), 6,
                     {"surface 'x': unknown material 'gold'"});
}

TEST(SceneErrors, DuplicateSurfaceName) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "ok", "material": "grey", )" + kSquare + "}"), 6,
                     {"surface 'ok': duplicate name", "first defined at bad.json:5:3"});
}

TEST(SceneErrors, DuplicateMaterialName) {
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": {"reflectance": [0.5, 0.5, 0.5]},
  "grey": {"reflectance": [0.2, 0.2, 0.2]})"),
                     3, {"material 'grey': duplicate name", "first defined at bad.json:2:3"});
}

TEST(SceneErrors, DuplicatePointLightName) {
  EXPECT_SCENE_ERROR(WithTopLevel(R"("point_lights": [
  {"name": "bulb", "position": [0, 0, 1], "power": [1, 1, 1]},
  {"name": "bulb", "position": [0, 0, 2], "power": [1, 1, 1]}])"),
                     5, {"point light 'bulb': duplicate name", "first defined at bad.json:4"});
}

TEST(SceneErrors, DuplicateKeyInSurface) {
  EXPECT_SCENE_ERROR(
      WithSurface(R"(  {"name": "x", "material": "grey", "name": "y", )" + kSquare + "}"), 6,
      {"duplicate key 'name' in surface"});
}

TEST(SceneErrors, EmptyName) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "", "material": "grey", )" + kSquare + "}"), 6,
                     {"surface name must not be empty"});
}

// --- Geometry --------------------------------------------------------------------------

TEST(SceneErrors, NonPlanar) {
  const SceneError e = ErrorOf(WithSurface(R"(  {"name": "x", "material": "grey",
   "vertices": [[0, 0, 0], [2, 0, 0], [2, 2, 0],
                [1, 3, 0.5], [0, 2, 0]]})"));
  EXPECT_EQ(e.loc().line, 8) << e.what();  // the vertex farthest from the plane
  EXPECT_THAT(e.what(), StartsWith("bad.json:8:17: surface 'x': not planar: vertex 3 is 0."));
  EXPECT_THAT(e.what(), HasSubstr("from the best-fit plane (tolerance 3.2e-05: the larger of "
                                  "1e-5 x diameter 3.2 and 4e-7 x the largest coordinate)"));
}

// What a float keeps of a coordinate is not a fault: a 7 mm quad with a corner 0.8 um out of
// plane 40 m from the origin (a float there rounds to 2.4 um) loads; the same quad at the
// origin, where the coordinates hold far more, is not planar.
TEST(SceneErrors, PlanarityToleratesTheCoordinatesPrecision) {
  const auto quad = [](double x0) {
    return WithSurface(R"(  {"name": "tile", "material": "grey", "vertices": [[)" +
                       FormatNumber(x0) + R"(, 0, 0], [)" + FormatNumber(x0 + 0.007) +
                       R"(, 0, 0], [)" + FormatNumber(x0 + 0.007) + R"(, 0.007, 8e-7], [)" +
                       FormatNumber(x0) + R"(, 0.007, 0]]})");
  };
  EXPECT_NO_THROW(ParseSceneJson(quad(40), "bad.json"));
  const SceneError e = ErrorOf(quad(0));
  EXPECT_THAT(e.what(), HasSubstr("not planar"));
}

TEST(SceneErrors, ZeroArea) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "sliver", "material": "grey",
   "vertices": [[0, 0, 0], [1, 0, 0], [0.5, 1e-14, 0]]})"),
                     7, {"surface 'sliver': zero area"});
}

TEST(SceneErrors, Collinear) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "line", "material": "grey",
   "vertices": [[0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]]})"),
                     7, {"surface 'line': zero area: its vertices are collinear"});
}

TEST(SceneErrors, CoincidentVertices) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey",
   "vertices": [[0, 0, 0], [1, 0, 0],
                [1, 0, 0], [0, 1, 0]]})"),
                     8, {"surface 'x': vertex 2 coincides with vertex 1"});
}

TEST(SceneErrors, SelfIntersecting) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "z", "material": "grey",
   "vertices": [[0, 0, 0], [2, 0, 0], [2, 2, 0], [1, -1, 0], [0, 2, 0]]})"),
                     7, {"surface 'z': not simple: edges 0-1 and 2-3 intersect"});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "bowtie", "material": "grey",
   "vertices": [[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]]})"),
                     7, {"surface 'bowtie': zero area", "crosses itself"});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "touch", "material": "grey",
   "vertices": [[0, 0, 0], [2, 0, 0], [2, 2, 0], [1, 0, 0], [0, 2, 0]]})"),
                     7, {"surface 'touch': not simple"});
}

TEST(SceneErrors, TooFewVertices) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey",
   "vertices": [[0, 0, 0], [1, 0, 0]]})"),
                     7, {"surface 'x': a polygon needs at least 3 vertices, got 2"});
}

TEST(SceneErrors, NumberTooLargeForADouble) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey",
   "vertices": [[0, 0, 0], [1e999, 0, 0], [0, 1, 0]]})"),
                     7, {"surface 'x'", "'vertices' holds 1e999", "not a finite number"});
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": {"reflectance": [0.5, 0.5, 0.5],
    "emission": [-1e400, 0, 0]})"),
                     3, {"material 'grey'", "-1e400", "not a finite number"});
}

// --- Materials and lights --------------------------------------------------------------

TEST(SceneErrors, ReflectanceOfOne) {
  const SceneError e = ErrorOf(WithMaterials(R"(  "grey": {"reflectance": [0.5, 1.0, 0.5]})"));
  EXPECT_STREQ(e.what(),
               "bad.json:2:33: material 'grey': reflectance must be in [0, 1), got 1 (green)");
}

TEST(SceneErrors, NegativeReflectance) {
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": {"reflectance": [-0.1, 0.5, 0.5]})"), 2,
                     {"material 'grey': reflectance must be in [0, 1), got -0.1 (red)"});
}

TEST(SceneErrors, NegativeEmission) {
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": {"reflectance": [0.5, 0.5, 0.5]},
  "lamp": {"emission": [1, 1, -2]})"),
                     3, {"material 'lamp': emission must be finite and >= 0, got -2 (blue)"});
}

TEST(SceneErrors, NegativePower) {
  EXPECT_SCENE_ERROR(WithTopLevel(R"("point_lights": [
  {"name": "bulb", "position": [0, 0, 1],
   "power": [10, -10, 10]}])"),
                     5, {"point light 'bulb': power must be finite and >= 0, got -10 (green)"});
}

TEST(SceneErrors, BadCamera) {
  EXPECT_SCENE_ERROR(WithTopLevel(R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0],
  "fov": 180})"),
                     4, {"camera: fov must be in (0, 180) degrees, got 180"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0],
  "up": [0, 0, 2]})"),
                     4, {"camera: up (0, 0, 2) must be non-zero and not along the view"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("camera": {"position": [0, 0, 5],
    "look_at": [0, 0, 5]})"),
                     4, {"camera: look_at must differ from position"});
}

// --- Files and syntax ------------------------------------------------------------------

TEST(SceneErrors, MissingFile) {
  const std::string path = ::testing::TempDir() + "/no-such-scene.json";
  try {
    LoadSceneJson(path);
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.loc().file, path);
    EXPECT_THAT(e.what(), StartsWith(path + ": cannot open scene file: no such file"));
  }
  try {
    LoadSceneJson(::testing::TempDir());
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a directory"));
  }
}

TEST(SceneErrors, SyntaxError) {
  EXPECT_SCENE_ERROR(R"({"materials": {},
 "surfaces": [
   {"name": "x" "material": "grey"}
 ]})",
                     3, {"invalid JSON", "syntax error"});
  EXPECT_SCENE_ERROR("", 1, {"invalid JSON"});
  EXPECT_SCENE_ERROR("{\"surfaces\": [],\n}", 2, {"invalid JSON"});
  EXPECT_SCENE_ERROR("{\"surfaces\": [] // a comment\n}", 1, {"invalid JSON"});
}

// --- Types and required keys -----------------------------------------------------------

TEST(SceneErrors, WrongTypes) {
  const std::string vertices_message =
      "'vertices' of surface 'x' must be an array of [x, y, z] numbers";
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey", "vertices": "square"})"), 6,
                     {vertices_message});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey",
     "vertices": [[0, 0, 0], [1, 0], [0, 1, 0]]})"),
                     7, {vertices_message});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey",
     "vertices": [[0, 0, 0], [1, "0", 0], [0, 1, true]]})"),
                     7, {vertices_message});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": 7, "material": "grey", )" + kSquare + "}"), 6,
                     {"'name' of surface #1 must be a string"});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": ["grey"], )" + kSquare + "}"), 6,
                     {"'material' of surface 'x' must be a string"});
  EXPECT_SCENE_ERROR(WithSurface("  42"), 6, {"surface #1 must be an object"});
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": {"reflectance": 0.5})"), 2,
                     {"'reflectance' of material 'grey' must be an array of 3 numbers"});
  EXPECT_SCENE_ERROR(WithMaterials(R"(  "grey": [0.5, 0.5, 0.5])"), 2,
                     {"material 'grey' must be an object"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0],
  "fov": "wide"})"),
                     4, {"'fov' of the camera must be a number"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("point_lights": {"bulb": {}})"), 3,
                     {"'point_lights' must be an array"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("name": ["x"])"), 3, {"'name' of the scene must be a string"});
  EXPECT_SCENE_ERROR("{\"materials\": [],\n \"surfaces\": []}", 1,
                     {"'materials' must be an object"});
  EXPECT_SCENE_ERROR("{\"surfaces\": {}}", 1, {"'surfaces' must be an array"});
  EXPECT_SCENE_ERROR("[]", 1, {"a scene must be a JSON object"});
}

TEST(SceneErrors, MissingRequiredKeys) {
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", "material": "grey"})"), 6,
                     {"surface 'x': missing required key 'vertices'"});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"name": "x", )" + kSquare + "}"), 6,
                     {"surface 'x': missing required key 'material'"});
  EXPECT_SCENE_ERROR(WithSurface(R"(  {"material": "grey", )" + kSquare + "}"), 6,
                     {"surface #1: missing required key 'name'"});
  EXPECT_SCENE_ERROR("{\"materials\": {}}", 1, {"scene: missing required key 'surfaces'"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("point_lights": [{"name": "bulb", "position": [0, 0, 1]}])"),
                     3, {"point light 'bulb': missing required key 'power'"});
  EXPECT_SCENE_ERROR(WithTopLevel(R"("camera": {"position": [0, 0, 5]})"), 3,
                     {"camera: missing required key 'look_at'"});
}

TEST(SceneErrors, NoSurfaces) {
  EXPECT_SCENE_ERROR("{\"name\": \"empty\",\n \"surfaces\": []}", 2,
                     {"scene 'empty' has no surfaces"});
}

// The line found for an item deep in a file is its own.
TEST(SceneErrors, LocatesItemsDeepInAFile) {
  std::string text =
      "{\"materials\": {\"grey\": {\"reflectance\": [0.5, 0.5, 0.5]}},\n \"surfaces\": [\n";
  for (int i = 0; i < 40; ++i) {
    const double x = 2.0 * i;
    const std::string z = i == 12 ? "0.3" : "0";
    text += "  {\"name\": \"desk-" + std::to_string(i) +
            "\", \"material\": \"grey\", \"vertices\": [[" + std::to_string(x) + ", 0, 0], [" +
            std::to_string(x + 1) + ", 0, 0], [" + std::to_string(x + 1) + ", 1, " + z + "], [" +
            std::to_string(x) + ", 1, 0]]}" + (i < 39 ? ",\n" : "\n");
  }
  text += "]}";
  const SceneError e = ErrorOf(text);
  EXPECT_EQ(e.loc().line, 15) << e.what();
  EXPECT_THAT(e.what(), HasSubstr("surface 'desk-12': not planar"));
}

TEST(SceneErrors, HostileInputNeverCrashes) {
  for (const std::string& text :
       {std::string(200000, '['), std::string(100000, '{'), std::string("\0\1\2", 3),
        std::string("{\"surfaces\": [") + std::string(50000, '[') + std::string(50000, ']') + "]}",
        std::string("{\"surfaces\": [{\"name\": \"x\", \"material\": \"m\", \"vertices\": [") +
            std::string(5000, '[') + std::string(5000, ']') + "]}]}",
        std::string("\"just a string\""), std::string("1e999"), std::string("\xFF\xFE{}")}) {
    EXPECT_THROW(ParseSceneJson(text, "bad.json"), SceneError);
  }
}

}  // namespace
}  // namespace hrad
