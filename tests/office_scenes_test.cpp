// office-floor and office-building: sizes like the paper's Soda Hall scenes, determinism,
// parameter errors, surfaces facing into their rooms or out of their solids, no overlaps,
// and closedness (no ray from a surface escapes or meets a back side; a solve loses no
// energy).
#include "scenes/office_scenes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "scenes/builtin.h"
#include "scenes/office_random.h"
#include "scenes/polygon.h"
#include "solver/shooting.h"
#include "solver/solver.h"
#include "solver/visibility.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

using ::testing::HasSubstr;

// The generators must be fast; a sanitizer or debug build is allowed to be slow.
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
constexpr bool kTimed = true;
#else
constexpr bool kTimed = false;
#endif

// Wall time, and CPU time of this thread: the bound is on the latter, which other
// processes on a busy machine do not inflate.
double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Timed {
  Scene scene;
  double cpu_seconds;
};

Timed Make(const std::string& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = ThreadSeconds();
  Scene s = MakeBuiltinScene(spec);
  const double cpu = ThreadSeconds() - c0;
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ office   ] %s: %zu surfaces, %zu patches, %d emitters, %.3f s (%.3f s CPU)\n",
              spec.c_str(), s.surfaces.size(), s.patches.size(), s.EmitterCount(), dt, cpu);
  return {std::move(s), cpu};
}

std::string ErrorOf(const std::string& spec) {
  try {
    MakeBuiltinScene(spec);
  } catch (const SceneError& e) {
    EXPECT_EQ(e.loc().file, spec);
    return e.message();
  }
  ADD_FAILURE() << "no error for " << spec;
  return "";
}

OfficeParams Parse(const std::string& args, bool building) {
  const BuiltinScene* b = FindBuiltinScene(building ? "office-building" : "office-floor");
  SceneParameters params;
  for (const SceneParameter& p : b->parameters) params[p.name] = p.default_value;
  size_t start = 0;
  while (start < args.size()) {
    const size_t comma = std::min(args.find(',', start), args.size());
    const std::string item = args.substr(start, comma - start);
    const size_t eq = item.find('=');
    params[item.substr(0, eq)] = item.substr(eq + 1);
    start = comma + 1;
  }
  return ParseOfficeParams(params, building);
}

bool Inside(const Bounds3& b, const Vec3& p) {
  return p.x > b.lo.x && p.x < b.hi.x && p.y > b.lo.y && p.y < b.hi.y && p.z > b.lo.z &&
         p.z < b.hi.z;
}

bool InsideAny(const std::vector<Bounds3>& cells, const Vec3& p) {
  for (const Bounds3& c : cells) {
    if (Inside(c, p)) return true;
  }
  return false;
}

// Interiors overlap by more than eps on every axis.
bool Overlap(const Bounds3& a, const Bounds3& b, double eps = 1e-9) {
  for (int i = 0; i < 3; ++i) {
    if (!(a.lo[i] < b.hi[i] - eps && b.lo[i] < a.hi[i] - eps)) return false;
  }
  return true;
}

Vec3 Centre(const Patch& p) {
  return p.shape == Shape::kTriangle ? p.Point(1.0 / 3, 1.0 / 3) : p.Point(0.5, 0.5);
}

// Closedness without the solver: rays leave every patch's front side in random directions
// (a fixed seed) and must meet the front side of a surface, never escape nor meet a back
// side (which would mean light reaching the inside of a wall or a solid). Hits closer than
// 1 mm are rays grazing an edge where another face begins, and are not counted.
struct RayCount {
  int64_t rays = 0, escaped = 0, back = 0;
  std::string first_bad;
};

RayCount CastFromEveryPatch(const Scene& s, int rays_per_patch) {
  const Visibility visibility(s);
  OfficeRng rng(12345);
  RayCount count;
  for (const Patch& p : s.patches) {
    const Vec3 n = p.Normal(), a = Normalize(p.edge_u), b = Cross(n, a);
    for (int k = 0; k < rays_per_patch; ++k) {
      double u = rng.Uniform(0.02, 0.98), v = rng.Uniform(0.02, 0.98);
      if (p.shape == Shape::kTriangle && u + v > 0.98) u = 0.98 - u, v = 0.98 - v;
      const double r = rng.Uniform(), phi = 2 * 3.141592653589793 * rng.Uniform();
      const Vec3 d = a * (std::sqrt(r) * std::cos(phi)) + b * (std::sqrt(r) * std::sin(phi)) +
                     n * std::sqrt(1 - r);
      const RayHit hit = visibility.Intersect(p.Point(u, v) + n * 1e-4, d);
      ++count.rays;
      const bool bad = !hit.hit || (!hit.front && hit.t > 1e-3);
      count.escaped += !hit.hit;
      count.back += hit.hit && !hit.front && hit.t > 1e-3;
      if (bad && count.first_bad.empty()) {
        count.first_bad = s.surfaces[p.surface].name +
                          (hit.hit ? " -> back of " + s.surfaces[s.patches[hit.patch].surface].name
                                   : " -> escapes");
      }
    }
  }
  return count;
}

// --- Sizes: the paper's scenes -------------------------------------------------------

TEST(OfficeFloor, DefaultIsThePapersFloor) {
  const Timed t = Make("office-floor");
  const Scene& s = t.scene;
  EXPECT_NEAR(static_cast<double>(s.surfaces.size()), 8500, 0.05 * 8500);
  EXPECT_EQ(s.EmitterCount(), 52);
  for (const Patch& p : s.patches) EXPECT_EQ(p.shape, Shape::kParallelogram);
  EXPECT_EQ(s.patches.size(), s.surfaces.size());
  ASSERT_TRUE(s.camera.has_value());
  // Emitters are 0.6 x 1.2 m ceiling tiles facing down.
  for (const Surface& surface : s.surfaces) {
    if (MaxComponent(s.materials[surface.material].emission) == 0) continue;
    const Patch& p = s.patches[surface.first_patch];
    EXPECT_NEAR(p.Area(), 0.72, 1e-9) << surface.name;
    EXPECT_NEAR(p.Normal().z, -1, 1e-12) << surface.name;
  }
}

TEST(OfficeFloor, FurnishedHasAHundredThousandSurfaces) {
  const Timed t = Make("office-floor:furnished=1");
  EXPECT_NEAR(static_cast<double>(t.scene.surfaces.size()), 100000, 0.1 * 100000);
  EXPECT_EQ(t.scene.EmitterCount(), 52);
  if (kTimed) {
    EXPECT_LT(t.cpu_seconds, 3.0);
  }
}

TEST(OfficeBuilding, ThreeFurnishedFloorsAreThePapersBuilding) {
  const Timed t = Make("office-building");
  EXPECT_NEAR(static_cast<double>(t.scene.surfaces.size()), 320000, 0.1 * 320000);
  EXPECT_EQ(t.scene.EmitterCount(), 3 * 52);
  if (kTimed) {
    EXPECT_LT(t.cpu_seconds, 3.0);
  }
  ASSERT_TRUE(t.scene.camera.has_value());
}

TEST(OfficeBuilding, StoreysStackOnClosedSlabs) {
  const Scene one = MakeBuiltinScene("office-building:floors=1,furnished=0,stairs=0");
  const Scene two = MakeBuiltinScene("office-building:floors=2,furnished=0,stairs=0,slab=0.4");
  EXPECT_EQ(two.EmitterCount(), 2 * one.EmitterCount());
  EXPECT_NEAR(two.Bounds().hi.z, 2 * 2.7 + 0.4, 1e-12);
  // Ceilings of the lower storey at 2.7 face down, floors of the upper one at 3.1 face up.
  int ceilings = 0, floors = 0;
  for (const Patch& p : two.patches) {
    const double z = p.Point(0.5, 0.5).z, nz = p.Normal().z;
    if (std::fabs(z - 2.7) < 1e-9) {
      EXPECT_LT(nz, -0.999);
      ++ceilings;
    }
    if (std::fabs(z - 3.1) < 1e-9) {
      EXPECT_GT(nz, 0.999);
      ++floors;
    }
  }
  EXPECT_GT(ceilings, 1000);
  EXPECT_GT(floors, 1000);
}

// --- Parameters ----------------------------------------------------------------------

TEST(OfficeScenes, AreDocumentedInTheRegistry) {
  for (const char* name : {"office-floor", "office-building"}) {
    const BuiltinScene* b = FindBuiltinScene(name);
    ASSERT_NE(b, nullptr) << name;
    std::set<std::string> names;
    for (const SceneParameter& p : b->parameters) names.insert(p.name);
    for (const char* p : {"seed", "furnished", "clutter", "rooms", "corridors", "bay", "depth",
                          "height", "tile", "floor_tile", "panel"}) {
      EXPECT_EQ(names.count(p), 1u) << name << " " << p;
    }
  }
  const BuiltinScene* b = FindBuiltinScene("office-building");
  for (const char* p : {"floors", "stairs", "slab"}) {
    EXPECT_TRUE(std::any_of(b->parameters.begin(), b->parameters.end(),
                            [&](const SceneParameter& q) { return q.name == p; }))
        << p;
  }
  const Scene s = MakeBuiltinScene("office-floor:furnished=1,seed=3,rooms=2");
  EXPECT_EQ(s.name, "office-floor:furnished=1,seed=3,rooms=2");
}

TEST(OfficeScenes, BadParametersNameThemselves) {
  EXPECT_THAT(ErrorOf("office-floor:seed=-1"), HasSubstr("parameter 'seed' must be an integer"));
  EXPECT_THAT(ErrorOf("office-floor:seed=1.5"), HasSubstr("parameter 'seed'"));
  EXPECT_THAT(ErrorOf("office-floor:seed=abc"), HasSubstr("parameter 'seed'"));
  EXPECT_THAT(ErrorOf("office-floor:rooms=0"), HasSubstr("parameter 'rooms' must be in [1, 200]"));
  EXPECT_THAT(ErrorOf("office-floor:rooms=2.5"), HasSubstr("parameter 'rooms' must be an integer"));
  EXPECT_THAT(ErrorOf("office-floor:rooms=1e9"), HasSubstr("parameter 'rooms'"));
  EXPECT_THAT(ErrorOf("office-floor:rooms=99999999999999999999"), HasSubstr("parameter 'rooms'"));
  EXPECT_THAT(ErrorOf("office-floor:corridors=9"), HasSubstr("parameter 'corridors'"));
  EXPECT_THAT(ErrorOf("office-floor:furnished=2"), HasSubstr("parameter 'furnished'"));
  EXPECT_THAT(ErrorOf("office-floor:furnished=yes"), HasSubstr("parameter 'furnished'"));
  EXPECT_THAT(ErrorOf("office-floor:clutter=1.5"), HasSubstr("parameter 'clutter'"));
  EXPECT_THAT(ErrorOf("office-floor:bay=-3"), HasSubstr("parameter 'bay' must be in"));
  EXPECT_THAT(ErrorOf("office-floor:bay=1e300"), HasSubstr("parameter 'bay'"));
  EXPECT_THAT(ErrorOf("office-floor:depth=nan"), HasSubstr("parameter 'depth'"));
  EXPECT_THAT(ErrorOf("office-floor:height=2"), HasSubstr("parameter 'height'"));
  EXPECT_THAT(ErrorOf("office-floor:wall=0"), HasSubstr("parameter 'wall'"));
  EXPECT_THAT(ErrorOf("office-floor:tile=0"), HasSubstr("parameter 'tile'"));
  EXPECT_THAT(ErrorOf("office-floor:floor_tile=-1"), HasSubstr("parameter 'floor_tile'"));
  EXPECT_THAT(ErrorOf("office-floor:panel=inf"), HasSubstr("parameter 'panel'"));
  EXPECT_THAT(ErrorOf("office-floor:corridor_width=0.5"), HasSubstr("parameter 'corridor_width'"));
  EXPECT_THAT(ErrorOf("office-floor:floors=2"), HasSubstr("unknown parameter 'floors'"));
  EXPECT_THAT(ErrorOf("office-building:floors=11"),
              HasSubstr("parameter 'floors' must be in [1, 10]"));
  EXPECT_THAT(ErrorOf("office-building:floors=0"), HasSubstr("parameter 'floors'"));
  EXPECT_THAT(ErrorOf("office-building:stairs=3"), HasSubstr("parameter 'stairs'"));
  EXPECT_THAT(ErrorOf("office-building:slab=5"), HasSubstr("parameter 'slab'"));
  // The flights of a tall storey need a deep stairwell.
  EXPECT_THAT(ErrorOf("office-building:height=6,depth=5"), HasSubstr("parameter 'depth'"));
  EXPECT_NO_THROW(MakeBuiltinScene("office-building:height=6,depth=5,stairs=0,floors=1,rooms=1"));
  // Enormous scenes are refused before anything is allocated, naming what to change.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf("office-floor:rooms=200,corridors=8,tile=0.2,floor_tile=0.2,panel=0.2"),
              HasSubstr("over the limit of 1000000: lower 'rooms'"));
  EXPECT_THAT(ErrorOf("office-building:floors=10,rooms=200"), HasSubstr("'floors'"));
  EXPECT_THAT(ErrorOf("office-floor:bay=12,depth=20,tile=0.2,floor_tile=0.2,rooms=200"),
              HasSubstr("surfaces"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

// --- Determinism ---------------------------------------------------------------------

void ExpectIdentical(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  ASSERT_EQ(a.patches.size(), b.patches.size());
  for (size_t i = 0; i < a.surfaces.size(); ++i) {
    ASSERT_EQ(a.surfaces[i].name, b.surfaces[i].name);
    ASSERT_EQ(a.surfaces[i].material, b.surfaces[i].material);
  }
  for (size_t i = 0; i < a.patches.size(); ++i) {
    const Patch &p = a.patches[i], &q = b.patches[i];
    ASSERT_TRUE(p.shape == q.shape && p.surface == q.surface && p.origin == q.origin &&
                p.edge_u == q.edge_u && p.edge_v == q.edge_v)
        << i;
  }
}

bool SameGeometry(const Scene& a, const Scene& b) {
  if (a.patches.size() != b.patches.size()) return false;
  for (size_t i = 0; i < a.patches.size(); ++i) {
    const Patch &p = a.patches[i], &q = b.patches[i];
    if (!(p.origin == q.origin && p.edge_u == q.edge_u && p.edge_v == q.edge_v)) return false;
  }
  return true;
}

TEST(OfficeScenes, SameSpecSameBits) {
  for (const char* spec : {"office-floor", "office-floor:furnished=1,rooms=6,seed=3",
                           "office-building:rooms=4,floors=2"}) {
    SCOPED_TRACE(spec);
    ExpectIdentical(MakeBuiltinScene(spec), MakeBuiltinScene(spec));
  }
}

TEST(OfficeScenes, DifferentSeedsDiffer) {
  // The layout (labs, lecture room, doors) and the furniture both follow the seed.
  EXPECT_FALSE(SameGeometry(MakeBuiltinScene("office-floor:seed=1"),
                            MakeBuiltinScene("office-floor:seed=2")));
  EXPECT_FALSE(SameGeometry(MakeBuiltinScene("office-floor:seed=1,rooms=1,furnished=1"),
                            MakeBuiltinScene("office-floor:seed=2,rooms=1,furnished=1")));
  // Emitters do not depend on the seed.
  for (int seed = 0; seed < 5; ++seed) {
    EXPECT_EQ(MakeBuiltinScene("office-floor:seed=" + std::to_string(seed)).EmitterCount(), 52);
  }
}

TEST(OfficeScenes, SizeKnobsMakeSmallScenes) {
  const Scene s = MakeBuiltinScene("office-floor:rooms=1,tile=100,floor_tile=100,panel=100");
  EXPECT_LT(s.surfaces.size(), 100u);
  EXPECT_EQ(s.EmitterCount(), 3);  // two offices and the corridor
  const Scene f = MakeBuiltinScene(
      "office-floor:rooms=1,furnished=1,clutter=0,tile=100,"
      "floor_tile=100,panel=100");
  EXPECT_LT(f.surfaces.size(), 1000u);
  EXPECT_GT(f.surfaces.size(), s.surfaces.size() + 100);
  EXPECT_GT(MakeBuiltinScene("office-floor:corridors=2").EmitterCount(), 52);
}

// --- Orientation, overlaps, closedness -------------------------------------------------

struct Case {
  std::string args;
  bool building;
  bool solve;  // small enough for the solver in a unit test
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << (c.building ? "office-building:" : "office-floor:") << c.args;
}

class SmallOffice : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    params_ = Parse(GetParam().args, GetParam().building);
    scene_ = MakeOfficeScene(params_, GetParam().building, &geometry_);
    ASSERT_EQ(geometry_.owners.size(), scene_.surfaces.size());
    for (const Bounds3& c : geometry_.cells) building_.Add(c);
  }
  OfficeParams params_;
  Scene scene_;
  OfficeGeometry geometry_;
  Bounds3 building_;
};

TEST_P(SmallOffice, SurfacesFaceIntoTheirRoomsAndOutOfTheirSolids) {
  const double offset = 1e-3;  // below every gap between pieces (3 mm and more)
  int checked = 0;
  for (size_t i = 0; i < scene_.surfaces.size(); ++i) {
    const Surface& surface = scene_.surfaces[i];
    const SurfaceOwner owner = geometry_.owners[i];
    for (int k = 0; k < surface.patch_count; ++k) {
      const Patch& p = scene_.patches[surface.first_patch + k];
      const Vec3 front = Centre(p) + p.Normal() * offset;
      const Vec3 back = Centre(p) - p.Normal() * offset;
      ASSERT_TRUE(Inside(building_, front)) << surface.name;
      ASSERT_TRUE(InsideAny(geometry_.cells, front)) << surface.name << " faces into a wall";
      if (owner.cell >= 0) {
        ASSERT_TRUE(Inside(geometry_.cells[owner.cell], front)) << surface.name;
        ASSERT_FALSE(InsideAny(geometry_.cells, back)) << surface.name << " has air behind it";
      } else {
        ASSERT_GE(owner.solid, 0);
        const OfficeSolid& own = geometry_.solids[owner.solid];
        ASSERT_FALSE(own.Contains(front, 1e-12)) << surface.name << " faces into its solid";
        ASSERT_TRUE(own.Contains(back, 1e-12)) << surface.name << " is not on its solid";
      }
      // Where furniture touches a floor or another piece, both faces are cut away: nothing
      // that is emitted faces into a solid.
      for (const OfficeSolid& s : geometry_.solids) {
        ASSERT_FALSE(s.Contains(front)) << surface.name << " faces into " << s.name;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<int>(scene_.patches.size()));
}

TEST_P(SmallOffice, SolidsStayInTheAirAndApart) {
  const auto& solids = geometry_.solids;
  for (size_t i = 0; i < solids.size(); ++i) {
    const OfficeSolid& a = solids[i];
    // Inside one air cell: never into a wall, a slab or a door passage.
    bool housed = false;
    for (const Bounds3& c : geometry_.cells) {
      housed |= a.bounds.lo.x >= c.lo.x && a.bounds.hi.x <= c.hi.x && a.bounds.lo.y >= c.lo.y &&
                a.bounds.hi.y <= c.hi.y && a.bounds.lo.z >= c.lo.z && a.bounds.hi.z <= c.hi.z;
    }
    ASSERT_TRUE(housed) << a.name;
    for (size_t j = i + 1; j < solids.size(); ++j) {
      const OfficeSolid& b = solids[j];
      if (a.item != b.item) {
        ASSERT_FALSE(Overlap(a.bounds, b.bounds, -0.02)) << a.name << " near " << b.name;
      } else if (a.box && b.box) {
        ASSERT_FALSE(Overlap(a.bounds, b.bounds)) << a.name << " in " << b.name;
      }
    }
  }
}

// No two faces lie in one plane with overlapping interiors (coincident back-to-back walls,
// a box face on a wall, a tile under a tile).
TEST_P(SmallOffice, NoCoplanarOverlaps) {
  struct Rect {
    double lo[2], hi[2];
    std::string name;
  };
  std::map<std::tuple<int, double>, std::vector<Rect>> planes;
  for (const Surface& surface : scene_.surfaces) {
    const Patch& p = scene_.patches[surface.first_patch];
    const Vec3 n = p.Normal();
    int axis = -1;
    for (int a = 0; a < 3; ++a) axis = std::fabs(n[a]) > 1 - 1e-12 ? a : axis;
    if (axis < 0 || surface.patch_count != 1) continue;
    Bounds3 b;
    for (const Vec3& c : p.Corners()) b.Add(c);
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    planes[{axis, b.lo[axis]}].push_back({{b.lo[u], b.lo[v]}, {b.hi[u], b.hi[v]}, surface.name});
  }
  for (const auto& [plane, rects] : planes) {
    for (size_t i = 0; i < rects.size(); ++i) {
      for (size_t j = i + 1; j < rects.size(); ++j) {
        const Rect &a = rects[i], &b = rects[j];
        const bool overlap = a.lo[0] < b.hi[0] - 1e-9 && b.lo[0] < a.hi[0] - 1e-9 &&
                             a.lo[1] < b.hi[1] - 1e-9 && b.lo[1] < a.hi[1] - 1e-9;
        ASSERT_FALSE(overlap) << a.name << " and " << b.name;
      }
    }
  }
}

TEST_P(SmallOffice, IsClosed) {
  const RayCount c = CastFromEveryPatch(scene_, 24);
  EXPECT_EQ(c.escaped, 0) << c.first_bad;
  EXPECT_EQ(c.back, 0) << c.first_bad;
}

TEST_P(SmallOffice, SolvingLosesNoEnergy) {
  if (!GetParam().solve) GTEST_SKIP() << "too large to solve here";
  SolveOptions options;
  options.convergence = 0.99;
  // Not coarser: at epsilon 1e-2 every link may misplace 1 % of the scene's power, and a
  // 1 % balance is then luck (-1.3 % here with the stairs' slivers).
  options.epsilon = 1e-3;
  options.order = 1;
  options.force_all_effects = true;
  Solver solver(scene_, options);
  const SolveStats stats = RunShooting(solver);
  const EnergyAccount e = solver.Energy();
  std::printf("[ office   ] %s: %zu surfaces, %lld shots, %lld elements, %.2f s\n",
              GetParam().args.c_str(), scene_.surfaces.size(),
              static_cast<long long>(stats.shooting_iterations),
              static_cast<long long>(stats.elements), stats.wall_seconds);
  EXPECT_GE(stats.convergence, 0.99);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(e.absorbed[c] + e.unshot[c], e.emitted[c], 0.01 * e.emitted[c])
        << "channel " << c << ": absorbed " << e.absorbed[c] << " unshot " << e.unshot[c];
  }
  testing::ExpectNoEnergyGained(e);
}

const char* kCoarse = ",tile=100,floor_tile=100,panel=100";

INSTANTIATE_TEST_SUITE_P(
    Scenes, SmallOffice,
    ::testing::Values(
        Case{std::string("rooms=1") + kCoarse, false, true},
        Case{std::string("rooms=2,seed=5,furnished=1,clutter=0,bay=2.6,depth=3.2") + kCoarse, false,
             false},
        Case{std::string("rooms=1,floors=2,furnished=0,stairs=1") + kCoarse, true, true},
        Case{"rooms=3,seed=2,furnished=1,clutter=0.3", false, false},
        Case{"rooms=2,floors=3,furnished=1,stairs=1,clutter=0.2,seed=4", true, false}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return std::string("case").append(std::to_string(param.index));
    });

TEST(OfficeScenes, DefaultFloorsAreClosed) {
  for (const auto& [spec, rays] : {std::pair{"office-floor", 8}, {"office-floor:furnished=1", 2}}) {
    const RayCount c = CastFromEveryPatch(MakeBuiltinScene(spec), rays);
    std::printf("[ office   ] %s: %lld rays, %lld escaped, %lld met a back side\n", spec,
                static_cast<long long>(c.rays), static_cast<long long>(c.escaped),
                static_cast<long long>(c.back));
    EXPECT_EQ(c.escaped, 0) << spec << ": " << c.first_bad;
    EXPECT_EQ(c.back, 0) << spec << ": " << c.first_bad;
  }
}

// A furnished room (many touching faces) keeps its energy at order 2 (effects forced on,
// so black surfaces' absorption counts too), and receiver culling does not change the
// answer: the same scene with culling off agrees in total and surface by surface. At
// convergence 0.99 what is left unshot decides too: culling moves the order of the last
// shots, and a drawer front that shot before convergence in one run and not in the other
// put its handle's top 10.7 % apart (0.6487 and 0.5860; at 0.999: 0.65442 in both).
TEST(OfficeScenes, FurnishedSolveLosesNoEnergyAndCullingChangesNothing) {
  const Scene s = MakeBuiltinScene(
      "office-floor:rooms=2,seed=5,furnished=1,clutter=0,bay=2.6,depth=3.2,tile=100,"
      "floor_tile=100,panel=100");
  SolveOptions options;
  options.convergence = 0.999;
  options.epsilon = 1e-3;
  options.order = 2;
  options.force_all_effects = true;
  Solver culled(s, options);
  RunShooting(culled);
  const EnergyAccount e = culled.Energy();
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(e.absorbed[c] + e.unshot[c], e.emitted[c], 0.01 * e.emitted[c]) << c;
  testing::ExpectNoEnergyGained(e);
  options.cull = false;
  Solver full(s, options);
  RunShooting(full);
  const auto a = culled.SurfaceResults(), b = full.SurfaceResults();
  double ta = 0, tb = 0;
  int compared = 0, within = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ta += a[i].radiosity[0] * a[i].area;
    tb += b[i].radiosity[0] * b[i].area;
    if (b[i].radiosity[0] <= 1e-3) continue;
    ++compared;
    within += std::fabs(a[i].radiosity[0] - b[i].radiosity[0]) <= 0.01 * b[i].radiosity[0];
    EXPECT_NEAR(a[i].radiosity[0], b[i].radiosity[0], 0.05 * b[i].radiosity[0]) << a[i].name;
  }
  EXPECT_NEAR(ta, tb, 1e-3 * tb);
  // Measured: 98.9 % within 1 % (99.4 % with the quick links' ratio, before its bias was taken
  // off at orders 2 and 3: the unbiased few-ray estimates are noisier link by link).
  EXPECT_GE(within, 0.985 * compared);
}

TEST(OfficeScenes, CameraLooksAtADeskFromInsideAnOffice) {
  OfficeGeometry geometry;
  const Scene s = MakeOfficeScene(Parse("rooms=3,furnished=1", false), false, &geometry);
  ASSERT_TRUE(s.camera.has_value());
  const Camera& c = *s.camera;
  int room = -1;
  for (size_t i = 0; i < geometry.cells.size(); ++i) {
    if (Inside(geometry.cells[i], c.position)) room = static_cast<int>(i);
  }
  ASSERT_GE(room, 0);
  EXPECT_TRUE(Inside(geometry.cells[room], c.look_at));
  for (const OfficeSolid& solid : geometry.solids) EXPECT_FALSE(solid.Contains(c.position));
  // It looks at a desk top from above.
  bool at_desk = false;
  for (const OfficeSolid& solid : geometry.solids) {
    at_desk |= solid.name.find(".desk") != std::string::npos && solid.name.ends_with(".top") &&
               std::fabs(solid.bounds.Center().x - c.look_at.x) < 1e-9;
  }
  EXPECT_TRUE(at_desk);
  EXPECT_LT(c.look_at.z, c.position.z);
}

// office-room: one furnished office of a small floor, cut out with its light, for the tests
// and quick runs; the camera stands inside it.
TEST(OfficeScenes, OfficeRoomIsOneFurnishedOffice) {
  const Scene s = MakeBuiltinScene("office-room");
  EXPECT_EQ(s.surfaces.size(), 388u);
  EXPECT_EQ(s.EmitterCount(), 1);
  Bounds3 bounds;
  std::set<std::string> items;
  int chair = 0;
  for (const Surface& f : s.surfaces) {
    ASSERT_EQ(f.name.rfind("s0.office1.", 0), 0u) << f.name;
    chair += f.name.find(".chair") != std::string::npos;
    items.insert(f.name.substr(11, f.name.find('.', 11) - 11));
    for (const Vec3& v : f.vertices) bounds.Add(v);
  }
  for (const char* item : {"desk0", "bookcase1", "bookcase2", "cabinet3", "whiteboard4", "floor",
                           "ceiling", "light0"})
    EXPECT_EQ(items.count(item), 1u) << item;
  EXPECT_GT(chair, 10);
  ASSERT_TRUE(s.camera.has_value());
  for (const Vec3& p : {s.camera->position, s.camera->look_at}) {
    EXPECT_GT(p.x, bounds.lo.x);
    EXPECT_LT(p.x, bounds.hi.x);
    EXPECT_GT(p.y, bounds.lo.y);
    EXPECT_LT(p.y, bounds.hi.y);
    EXPECT_GT(p.z, bounds.lo.z);
    EXPECT_LT(p.z, bounds.hi.z);
  }
}

}  // namespace
}  // namespace hrad
