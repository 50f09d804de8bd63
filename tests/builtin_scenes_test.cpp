// Built-in scenes: each builds, takes its parameters, and faces the way it should.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "scenes/builtin.h"
#include "scenes/polygon.h"

namespace hrad {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const Surface& Named(const Scene& s, const std::string& name) {
  for (const Surface& surface : s.surfaces) {
    if (surface.name == name) return surface;
  }
  ADD_FAILURE() << "no surface " << name;
  return s.surfaces.front();
}

Vec3 Centroid(const std::vector<Vec3>& v) {
  Vec3 c;
  for (const Vec3& p : v) c += p;
  return c / static_cast<double>(v.size());
}

Vec3 UnitNormal(const Surface& s) { return Normalize(NewellNormal(s.vertices)); }

std::string MessageOf(const std::string& spec) {
  try {
    MakeBuiltinScene(spec);
  } catch (const SceneError& e) {
    EXPECT_EQ(e.loc().file, spec);
    EXPECT_THAT(e.what(), StartsWith(spec + ": "));
    return e.message();
  }
  ADD_FAILURE() << "no error for " << spec;
  return "";
}

class EveryBuiltin : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBuiltin, BuildsWithItsDefaults) {
  const BuiltinScene* b = FindBuiltinScene(GetParam());
  ASSERT_NE(b, nullptr);
  EXPECT_FALSE(b->description.empty());
  for (const SceneParameter& p : b->parameters) {
    EXPECT_FALSE(p.description.empty()) << p.name;
    EXPECT_FALSE(p.default_value.empty()) << p.name;
  }
  const Scene s = MakeBuiltinScene(b->name);
  EXPECT_EQ(s.name, b->name);
  EXPECT_GE(s.EmitterCount(), 1);
  // Every patch faces the way its surface does and none is degenerate.
  for (const Patch& p : s.patches) {
    EXPECT_GT(p.Area(), 1e-6);
    EXPECT_GT(Dot(p.Normal(), UnitNormal(s.surfaces[p.surface])), 0.999999);
  }
  // Explicit defaults give the same scene.
  std::string spec = b->name;
  for (size_t i = 0; i < b->parameters.size(); ++i) {
    spec += (i == 0 ? ":" : ",") + b->parameters[i].name + "=" + b->parameters[i].default_value;
  }
  EXPECT_EQ(MakeBuiltinScene(spec).TotalArea(), s.TotalArea());
}

std::vector<std::string> BuiltinNames() {
  std::vector<std::string> names;
  for (const BuiltinScene& b : BuiltinScenes()) names.push_back(b.name);
  return names;
}
INSTANTIATE_TEST_SUITE_P(All, EveryBuiltin, ::testing::ValuesIn(BuiltinNames()), [](const auto& p) {
  std::string n = p.param;
  for (char& c : n) c = c == '-' ? '_' : c;
  return n;
});

TEST(BuiltinScenes, RegistryHasTheContractedScenes) {
  for (const char* name : {"cornell", "furnace", "parallel-plates", "perpendicular-plates"}) {
    EXPECT_NE(FindBuiltinScene(name), nullptr) << name;
  }
  EXPECT_TRUE(IsBuiltinSceneSpec("cornell"));
  EXPECT_TRUE(IsBuiltinSceneSpec("furnace:reflectance=0.8"));
  EXPECT_TRUE(IsBuiltinSceneSpec("furnace:bogus"));  // a built-in; MakeBuiltinScene says why not
  EXPECT_FALSE(IsBuiltinSceneSpec("cornel"));
  EXPECT_FALSE(IsBuiltinSceneSpec(""));
  EXPECT_FALSE(IsBuiltinSceneSpec("scene.json"));
}

TEST(BuiltinScenes, BadSpecsAreRejected) {
  EXPECT_THAT(MessageOf("cornel"),
              HasSubstr("unknown built-in scene 'cornel' (built-ins: cornell,"));
  EXPECT_EQ(MessageOf("furnace:colour=1"),
            "unknown parameter 'colour' for built-in scene 'furnace' (parameters: reflectance, "
            "emission, length, tiles)");
  EXPECT_THAT(MessageOf("cornell:size=2"), HasSubstr("(it takes none)"));
  EXPECT_EQ(MessageOf("parallel-plates:distance=abc"),
            "parameter 'distance' must be a number, got 'abc'");
  EXPECT_EQ(MessageOf("parallel-plates:distance=1e999"),
            "parameter 'distance' must be a number, got '1e999'");
  EXPECT_EQ(MessageOf("parallel-plates:width=-1"), "parameter 'width' must be > 0, got -1");
  EXPECT_EQ(MessageOf("furnace:emission=1,emission=2"), "parameter 'emission' given twice");
  EXPECT_THAT(MessageOf("furnace:reflectance"), HasSubstr("expected key=value"));
  EXPECT_THAT(MessageOf("furnace:"), HasSubstr("expected key=value"));
  EXPECT_THAT(MessageOf("furnace:emission=1,"), HasSubstr("expected key=value"));
  EXPECT_EQ(MessageOf("furnace:emission="), "parameter 'emission' has no value");
  // The builder's own checks apply, located at the spec.
  EXPECT_EQ(MessageOf("furnace:reflectance=1"),
            "material 'wall': reflectance must be in [0, 1), got 1 (red)");
  EXPECT_EQ(MessageOf("furnace:emission=-1"),
            "material 'wall': emission must be finite and >= 0, got -1 (red)");
}

TEST(BuiltinScenes, ParallelPlatesDefaultIsTheDesignExample) {
  const Scene s = MakeBuiltinScene("parallel-plates");
  EXPECT_EQ(Named(s, "emitter").vertices,
            (std::vector<Vec3>{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}));
  EXPECT_EQ(Named(s, "receiver").vertices,
            (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  EXPECT_EQ(s.materials[Named(s, "emitter").material].emission, (Rgb{1, 1, 1}));
  EXPECT_EQ(s.materials[Named(s, "emitter").material].reflectance, (Rgb{0, 0, 0}));
  EXPECT_EQ(s.materials[Named(s, "receiver").material].reflectance, (Rgb{0.5, 0.5, 0.5}));
  EXPECT_TRUE(s.point_lights.empty());
}

TEST(BuiltinScenes, ParallelPlatesParameters) {
  const Scene s = MakeBuiltinScene("parallel-plates: distance = 2, width=3,height=0.5");
  EXPECT_EQ(s.name, "parallel-plates: distance = 2, width=3,height=0.5");
  const Surface& e = Named(s, "emitter");
  const Surface& r = Named(s, "receiver");
  for (const Vec3& v : e.vertices) EXPECT_EQ(v.z, 2);
  EXPECT_DOUBLE_EQ(s.patches[e.first_patch].Area(), 1.5);
  EXPECT_DOUBLE_EQ(s.patches[r.first_patch].Area(), 1.5);
  EXPECT_EQ(UnitNormal(e), (Vec3{0, 0, -1}));
  EXPECT_EQ(UnitNormal(r), (Vec3{0, 0, 1}));
  EXPECT_EQ(s.Bounds().hi, (Vec3{3, 0.5, 2}));
}

TEST(BuiltinScenes, PerpendicularPlates) {
  const Scene d = MakeBuiltinScene("perpendicular-plates");
  EXPECT_EQ(Named(d, "emitter").vertices,
            (std::vector<Vec3>{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}));
  EXPECT_EQ(Named(d, "receiver").vertices,
            (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  const Scene s = MakeBuiltinScene("perpendicular-plates:length=2,width=3,height=0.5");
  const Surface& e = Named(s, "emitter");
  const Surface& r = Named(s, "receiver");
  EXPECT_EQ(UnitNormal(e), (Vec3{0, 1, 0}));
  EXPECT_EQ(UnitNormal(r), (Vec3{0, 0, 1}));
  EXPECT_DOUBLE_EQ(s.patches[e.first_patch].Area(), 1.0);
  EXPECT_DOUBLE_EQ(s.patches[r.first_patch].Area(), 6.0);
  EXPECT_EQ(s.Bounds().lo, (Vec3{0, 0, 0}));
  EXPECT_EQ(s.Bounds().hi, (Vec3{2, 3, 0.5}));
}

TEST(BuiltinScenes, FurnaceIsAClosedInwardFacingCube) {
  const Scene s = MakeBuiltinScene("furnace:reflectance=0.8,emission=2");
  ASSERT_EQ(s.surfaces.size(), 6u);
  EXPECT_DOUBLE_EQ(s.TotalArea(), 6.0);
  EXPECT_EQ(s.materials.at(0).reflectance, (Rgb{0.8, 0.8, 0.8}));
  EXPECT_EQ(s.materials.at(0).emission, (Rgb{2, 2, 2}));
  std::set<std::string> names;
  const Vec3 centre{0.5, 0.5, 0.5};
  for (const Surface& w : s.surfaces) {
    names.insert(w.name);
    EXPECT_NEAR(Dot(UnitNormal(w), Normalize(centre - Centroid(w.vertices))), 1.0, 1e-12) << w.name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"floor", "ceiling", "front", "back", "left", "right"}));
  // Closed and consistently oriented: every edge is met once, in the opposite direction.
  std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> edges;
  for (const Surface& w : s.surfaces) {
    for (size_t i = 0; i < w.vertices.size(); ++i) {
      const Vec3 a = w.vertices[i], b = w.vertices[(i + 1) % w.vertices.size()];
      ++edges[{{a.x, a.y, a.z}, {b.x, b.y, b.z}}];
    }
  }
  EXPECT_EQ(edges.size(), 24u);
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
  }
}

TEST(BuiltinScenes, FurnaceFloorAsTilesKeepsTheBoxAndItsExactAnswer) {
  const Scene s = MakeBuiltinScene("furnace:tiles=3,length=2");
  ASSERT_EQ(s.surfaces.size(), 5u + 9u);
  EXPECT_DOUBLE_EQ(s.TotalArea(), 10.0);  // floor and ceiling 2 m^2, four walls 1 or 2
  std::set<std::string> tiles;
  for (const Surface& w : s.surfaces)
    if (w.name.rfind("floor.", 0) == 0) {
      tiles.insert(w.name);
      EXPECT_NEAR(UnitNormal(w).z, 1.0, 1e-12) << w.name;
    }
  EXPECT_EQ(tiles.size(), 9u);
  EXPECT_TRUE(tiles.count("floor.2.2"));
  // The exact answer names every tile, the same B for all.
  const auto exact = BuiltinExactAnswers("furnace:tiles=3,reflectance=0.75");
  ASSERT_EQ(exact.size(), 14u);
  for (const ExactRadiosity& e : exact) EXPECT_DOUBLE_EQ(e.radiosity, 4.0) << e.surface;
  EXPECT_THAT(MessageOf("furnace:tiles=0"), HasSubstr("tiles"));
  EXPECT_THAT(MessageOf("furnace:tiles=1.5"), HasSubstr("tiles"));
}

TEST(BuiltinScenes, CornellBoxFacesTheRightWay) {
  const Scene s = MakeBuiltinScene("cornell");
  EXPECT_EQ(s.surfaces.size(), 17u);
  EXPECT_EQ(s.EmitterCount(), 1);
  const Vec3 box_centre{0.278, 0.2744, 0.2796};
  for (const char* wall :
       {"floor", "ceiling", "back-wall", "right-wall", "left-wall.a", "left-wall.b"}) {
    const Surface& w = Named(s, wall);
    EXPECT_GT(Dot(UnitNormal(w), Normalize(box_centre - Centroid(w.vertices))), 0.5) << wall;
  }
  EXPECT_EQ(s.materials[Named(s, "right-wall").material].name, "green");
  EXPECT_EQ(s.materials[Named(s, "left-wall.a").material].name, "red");
  EXPECT_EQ(s.materials[Named(s, "left-wall.b").material].name, "red");
  EXPECT_GT(Centroid(Named(s, "left-wall.a").vertices).x, 0.5);
  EXPECT_EQ(Centroid(Named(s, "right-wall").vertices).x, 0.0);

  for (const std::string block : {"short-block", "tall-block"}) {
    std::vector<Vec3> corners;
    for (const char* face : {".top", ".left", ".front", ".right", ".back"}) {
      for (const Vec3& v : Named(s, block + face).vertices) corners.push_back(v);
    }
    const Vec3 inside = Centroid(corners);
    const std::map<std::string, Vec3> facing = {{".top", {0, 1, 0}},
                                                {".left", {1, 0, 0}},
                                                {".front", {0, 0, -1}},
                                                {".right", {-1, 0, 0}},
                                                {".back", {0, 0, 1}}};
    for (const auto& [face, direction] : facing) {
      const Surface& f = Named(s, block + face);
      EXPECT_GT(Dot(UnitNormal(f), Centroid(f.vertices) - inside), 0)
          << block + face << " faces in";
      EXPECT_GT(Dot(UnitNormal(f), direction), 0.9) << block + face << " is misnamed";
    }
  }

  const Surface& light = Named(s, "light");
  EXPECT_EQ(s.materials[light.material].emission, (Rgb{50, 40, 25}));
  EXPECT_EQ(s.materials[light.material].reflectance, (Rgb{0.78, 0.78, 0.78}));
  EXPECT_NEAR(UnitNormal(light).y, -1.0, 1e-12);
  for (const Vec3& v : light.vertices) EXPECT_NEAR(v.y, 0.5478, 1e-12);
  EXPECT_NEAR(s.patches[light.first_patch].Area(), 0.130 * 0.105, 1e-12);

  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->position, (Vec3{0.278, 0.273, -0.8}));
  EXPECT_EQ(s.camera->look_at, (Vec3{0.278, 0.273, 0}));
  EXPECT_EQ(s.camera->fov_degrees, 39.3);
}

}  // namespace
}  // namespace hrad
