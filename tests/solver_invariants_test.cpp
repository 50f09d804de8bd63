// Invariants of the solver core: determinism, effects selection never changing the answer,
// scale invariance, hierarchy consistency, and stability on hard cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scenes/builtin.h"
#include "solver/shooting.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

using testing::RelativeError;

// Cornell-like closed box with a light, a black panel, an occluding block, a point light
// and a surface facing away from everything: every effect has something to skip.
Scene EffectsScene() {
  SceneBuilder sb("effects");
  sb.AddMaterial("lamp", {0.5, 0.5, 0.5}, {10, 8, 6});
  sb.AddMaterial("wall", {0.7, 0.6, 0.5}, {0, 0, 0});
  sb.AddMaterial("black", {0, 0, 0}, {0, 0, 0});
  sb.AddSurface("floor", "wall", testing::RectZ(0, 1, 0, 1, 0, true));
  sb.AddSurface("ceiling", "wall", testing::RectZ(0, 1, 0, 1, 1, false));
  sb.AddSurface("lamp", "lamp", testing::RectZ(0.4, 0.6, 0.4, 0.6, 0.999, false));
  sb.AddSurface("back", "wall", {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}});
  sb.AddSurface("left", "black", {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}});
  sb.AddSurface("block-top", "wall", testing::RectZ(0.3, 0.5, 0.3, 0.5, 0.3, true));
  sb.AddSurface("block-side", "wall",
                {{0.5, 0.3, 0}, {0.5, 0.5, 0}, {0.5, 0.5, 0.3}, {0.5, 0.3, 0.3}});
  sb.AddSurface("outside", "wall",
                {{1.2, 0, 0}, {1.2, 0, 1}, {1.2, 1, 1}, {1.2, 1, 0}});  // faces +x, away
  sb.AddPointLight("bulb", {0.7, 0.3, 0.8}, {2, 2, 2});
  return std::move(sb).Build();
}

TEST(Effects, ForcingEveryEffectOnDoesNotChangeTheAnswer) {
  SolveOptions o;
  o.epsilon = 1e-3;
  const auto normal = testing::Solve(EffectsScene(), o);
  o.force_all_effects = true;
  const auto forced = testing::Solve(EffectsScene(), o);
  ASSERT_EQ(normal.surfaces.size(), forced.surfaces.size());
  for (size_t i = 0; i < normal.surfaces.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(forced.surfaces[i].radiosity[c], normal.surfaces[i].radiosity[c],
                  1e-6 * (1 + normal.surfaces[i].radiosity[c]))
          << normal.surfaces[i].name;
  // Forced, the black surface's absorption is accounted for: closed-box power balance.
  EXPECT_GT(forced.energy.absorbed[0], normal.energy.absorbed[0]);
}

TEST(Effects, AreDetectedFromTheScene) {
  SolveOptions o;
  const auto plates = testing::Solve(testing::ParallelPlates(1, 1, 1), o);
  EXPECT_FALSE(plates.effects.visibility);
  EXPECT_FALSE(plates.effects.direct_light);
  EXPECT_TRUE(plates.effects.interreflection);
  const auto box = testing::Solve(EffectsScene(), o);
  EXPECT_TRUE(box.effects.visibility);
  EXPECT_TRUE(box.effects.direct_light);
  // A lone emitter over a black floor: nothing reflects.
  const auto black = testing::Solve(testing::ParallelPlates(1, 1, 1, 0.0), o);
  EXPECT_FALSE(black.effects.interreflection);
  EXPECT_EQ(black.stats.counters.transfers, 0);
}

TEST(Determinism, SameInputSameBits) {
  SolveOptions o;
  o.epsilon = 1e-3;
  const auto a = testing::Solve(EffectsScene(), o);
  const auto b = testing::Solve(EffectsScene(), o);
  for (size_t i = 0; i < a.surfaces.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a.surfaces[i].radiosity[c], b.surfaces[i].radiosity[c]);
      EXPECT_EQ(a.surfaces[i].unshot[c], b.surfaces[i].unshot[c]);
    }
    EXPECT_EQ(a.surfaces[i].elements, b.surfaces[i].elements);
  }
  EXPECT_EQ(a.stats.counters.rays, b.stats.counters.rays);
}

TEST(ScaleInvariance, SameAnswerFromMillimetresToKilometres) {
  SolveOptions o;
  o.epsilon = 1e-3;
  const auto ref = testing::Solve(testing::ParallelPlates(1, 2, 0.5), o);
  for (double scale : {1e-3, 1e4}) {
    const auto r = testing::Solve(testing::ParallelPlates(1, 2, 0.5, 0.5, scale), o);
    EXPECT_LT(RelativeError(r.Get("receiver").radiosity[0], ref.Get("receiver").radiosity[0]), 1e-5)
        << "scale " << scale;
    EXPECT_EQ(r.stats.elements, ref.stats.elements) << "scale " << scale;
  }
}

TEST(Hierarchy, RootsStayConsistentWithTheirLeaves) {
  SolveOptions o;
  o.epsilon = 1e-3;
  Solver solver(EffectsScene(), o);
  RunShooting(solver);
  for (int p = 0; p < solver.patch_count(); ++p) {
    const ElementLayout& l = solver.layout(p);
    double leaves[3] = {0, 0, 0};
    VisitLeaves(solver.root(p), l, [&](const Element& e) {
      const double sqrt_a = std::sqrt(ElementFrame(solver.geometry(p), e).area);
      for (int c = 0; c < 3; ++c) leaves[c] += l.B(&e)[c * l.count()] * sqrt_a;
    });
    const double root_sqrt_a = std::sqrt(solver.geometry(p).area);
    for (int c = 0; c < 3; ++c) {
      const double root = l.B(solver.root(p))[c * l.count()] * root_sqrt_a;
      EXPECT_NEAR(leaves[c], root, 1e-5 * (1 + std::abs(root))) << "patch " << p;
    }
  }
}

// A receiver of which only a 1 % strip faces a far emitter: no node of the pair sees the
// other, so refinement has to look for the strip. It should look only as far as the strip
// can matter: to a coarse tolerance, not at all, and with at most a tenth of the threshold
// left out; to a fine one, until the strip's light is found. (It used to descend to the
// smallest elements whatever the tolerance: 80 % of the SPLASH room's element pairs.)
TEST(Hierarchy, LooksForWhatFacesOnlyWhereItCanMatter) {
  SceneBuilder sb("strip");
  sb.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
  sb.AddMaterial("grey", {0.5, 0.5, 0.5}, {0, 0, 0});
  sb.AddSurface("receiver", "grey", testing::RectZ(0, 1, 0, 1, 0, true));
  // In the plane x = 0.99, facing +x: the receiver's strip x > 0.99 is in front of it.
  sb.AddSurface("emitter", "lamp", {{0.99, 0, 5}, {0.99, 1, 5}, {0.99, 1, 6}, {0.99, 0, 6}});
  const Scene scene = std::move(sb).Build();
  auto solve = [&](double epsilon) {
    SolveOptions o;
    o.order = 1;
    o.epsilon = epsilon;
    o.cull = false;  // the rays of culling would settle it before refinement is asked
    return testing::Solve(scene, o);
  };
  const testing::Solved coarse = solve(1e-3), fine = solve(1e-9);
  const double emitted = 1.0;  // W: a 1 m^2 lamp of exitance 1
  const double got_fine = fine.Get("receiver").radiosity[0];
  const double got_coarse = coarse.Get("receiver").radiosity[0];
  EXPECT_GT(got_fine, 0) << "the strip's light was never found";
  EXPECT_LT(coarse.stats.elements, fine.stats.elements);
  EXPECT_LE(coarse.stats.elements, 5);
  // Radiosity of a 1 m^2 receiver of reflectance 0.5: its power is 0.5 of what it received.
  EXPECT_LE(std::abs(got_coarse - got_fine) / 0.5, 0.1 * 1e-3 * emitted);
}

TEST(Hierarchy, FindLeafReturnsTheLeafContainingThePoint) {
  SolveOptions o;
  o.epsilon = 1e-4;
  Solver solver(EffectsScene(), o);
  RunShooting(solver);
  for (int p = 0; p < solver.patch_count(); ++p) {
    const PatchGeometry& g = solver.geometry(p);
    for (double s : {0.01, 0.3, 0.49, 0.51, 0.9})
      for (double t : {0.02, 0.25, 0.5, 0.7}) {
        if (g.shape == Shape::kTriangle && s + t > 1) continue;
        const Element* leaf = FindLeaf(solver.root(p), g.shape, solver.layout(p), s, t);
        double es, et;
        PatchToElement(*leaf, s, t, &es, &et);
        EXPECT_GE(es, -1e-9);
        EXPECT_GE(et, -1e-9);
        if (g.shape == Shape::kTriangle)
          EXPECT_LE(es + et, 1 + 1e-9);
        else
          EXPECT_LE(std::max(es, et), 1 + 1e-9);
      }
  }
}

// Hard cases stay finite: reflectance 0.99, nearly coplanar plates, a sliver, touching faces.
TEST(Stability, HardCasesStayFinite) {
  SolveOptions o;
  o.epsilon = 1e-2;
  o.convergence = 0.99;
  {
    // Reflectance 0.99 amplifies any form-factor bias 99-fold: order 3 keeps it small. At
    // convergence c the radiosity still lacks what the remaining unshot radiosity dB (the
    // cube's mean) would add: B = E / (1 - rho) - dB rho / (1 - rho).
    SolveOptions o3 = o;
    o3.order = 3;
    const auto r = testing::Solve(testing::Furnace(0.99, 1.0), o3);
    const double db = r.energy.unshot[0] / 6;  // spread evenly over the cube by later shots
    for (const auto& s : r.surfaces) {
      ASSERT_TRUE(std::isfinite(s.radiosity[0])) << s.name;
      EXPECT_LT(RelativeError(s.radiosity[0], (1 - db * 0.99) / 0.01), 0.01) << s.name;
    }
  }
  {
    SceneBuilder sb("near-coplanar");
    sb.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
    sb.AddMaterial("grey", {0.5, 0.5, 0.5}, {0, 0, 0});
    sb.AddSurface("floor", "grey", testing::RectZ(0, 1, 0, 1, 0, true));
    // Tilted by 1e-4 rad, hinged at the floor's edge, facing the floor.
    sb.AddSurface("lid", "lamp", {{1, 0, 0}, {1, 1, 0}, {2, 1, 1e-4}, {2, 0, 1e-4}});
    sb.AddSurface("sliver", "grey", {{0.2, 0.5, 0.5}, {0.2005, 0.5, 0.5}, {0.8, 0.51, 0.5}});
    const auto r = testing::Solve(std::move(sb).Build(), o);
    for (const auto& s : r.surfaces)
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(s.radiosity[c])) << s.name;
        EXPECT_GE(s.radiosity[c], 0) << s.name;
      }
  }
}

// Furniture is full of long thin faces touching at right angles and facing each other across
// centimetre gaps (drawer fronts, cabinet bodies, shelf edges). A quadrature rule for the
// near-field remainder there once sent 22 times an emitter's power into a 2 cm drawer top,
// and the floor gained 15 % energy at order 2. Closed floor: absorbed + unshot = emitted; and
// nothing outshines the lights.
TEST(Stability, ThinTouchingFurnitureConservesEnergy) {
  SolveOptions o;
  o.order = 2;
  o.epsilon = 3e-4;
  const auto r = testing::Solve(
      MakeBuiltinScene("office-floor:rooms=1,furnished=1,clutter=0,bay=2.6,depth=3.2,tile=100,"
                       "floor_tile=100,panel=100"),
      o);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(r.energy.absorbed[c] + r.energy.unshot[c], r.energy.emitted[c],
                0.01 * r.energy.emitted[c])
        << "channel " << c;
  testing::ExpectNoEnergyGained(r.energy);
  double brightest_light = 0;
  for (const auto& s : r.surfaces)
    if (s.name.find("light") != std::string::npos)
      brightest_light = std::max(brightest_light, s.radiosity[0]);
  ASSERT_GT(brightest_light, 0);
  for (const auto& s : r.surfaces)
    for (int c = 0; c < 3; ++c) EXPECT_LE(s.radiosity[c], brightest_light * 1.01) << s.name;
}

TEST(Stability, ThinTouchingFurnitureStaysBoundedAtOrder3) {
  SolveOptions o;
  o.order = 3;
  o.epsilon = 1e-3;
  o.convergence = 0.99;
  const auto r = testing::Solve(MakeBuiltinScene("office-room"), o);
  testing::ExpectNoEnergyGained(r.energy, "the door is open: some light leaves");
  for (const auto& s : r.surfaces)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(s.radiosity[c], 0) << s.name;
      EXPECT_LE(s.radiosity[c], 41) << s.name;  // the light: E = 40 W/m^2 (plus reflection)
    }
}

// Another sequential order, solved twice (`a`, `b`): converged, the same bits both times, not
// the paper's order's answer, and every lit channel within 1 % of it.
void ExpectReorderedAndReproducible(const testing::Solved& paper, const testing::Solved& a,
                                    const testing::Solved& b, double convergence) {
  EXPECT_GE(a.stats.convergence, convergence);
  bool reordered = a.stats.shooting_iterations != paper.stats.shooting_iterations ||
                   a.stats.counters.links != paper.stats.counters.links;
  for (size_t i = 0; i < paper.surfaces.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a.surfaces[i].radiosity[c], b.surfaces[i].radiosity[c]);  // same order, same bits
      reordered |= a.surfaces[i].radiosity[c] != paper.surfaces[i].radiosity[c];
      const double want = paper.surfaces[i].radiosity[c];
      if (want < 1e-3 * paper.surfaces[0].radiosity[0]) continue;  // black channels
      EXPECT_NEAR(a.surfaces[i].radiosity[c], want, 0.01 * want) << paper.surfaces[i].name;
    }
  EXPECT_TRUE(reordered);
}

// SolveOptions::order_seed draws each shot among the surfaces with at least half the
// largest unshot power: a reproducible other order, which still converges to the answer.
TEST(ShootingOrder, SeedReordersReproduciblyAndKeepsTheAnswer) {
  SolveOptions o;
  o.epsilon = 1e-4;
  const auto paper = testing::Solve(MakeBuiltinScene("cornell"), o);
  o.order_seed = 7;
  ExpectReorderedAndReproducible(paper, testing::Solve(MakeBuiltinScene("cornell"), o),
                                 testing::Solve(MakeBuiltinScene("cornell"), o), o.convergence);
}

// SolveOptions::order_batch: several surfaces shoot at once, each from a snapshot, as idle
// workers do. Reproducible, converged, and the answer within 1 % of the paper's order; and
// the smaller shots make fewer links, as concurrency does (16 equal lamps, 16 at once:
// 62,692 links against 96,558 one at a time; emitter x16 made 47,091, transfer x16 42,145).
TEST(ShootingOrder, BatchShootsFromSnapshotsReproduciblyAndKeepsTheAnswer) {
  SolveOptions o;
  o.epsilon = 1e-4;
  const auto paper = testing::Solve(MakeBuiltinScene("cornell"), o);
  o.order_batch = 4;
  ExpectReorderedAndReproducible(paper, testing::Solve(MakeBuiltinScene("cornell"), o),
                                 testing::Solve(MakeBuiltinScene("cornell"), o), o.convergence);

  SolveOptions t;
  t.epsilon = 3e-3;
  t.convergence = 0.99;
  const auto one = testing::Solve(MakeBuiltinScene("tiny-emitters:n=16"), t);
  t.order_batch = 16;
  const auto sixteen = testing::Solve(MakeBuiltinScene("tiny-emitters:n=16"), t);
  EXPECT_GE(sixteen.stats.convergence, t.convergence);
  EXPECT_EQ(sixteen.stats.elements, one.stats.elements);  // nothing here refines by the shot
  EXPECT_LT(sixteen.stats.counters.links, 0.8 * one.stats.counters.links);
}

// On the mesh geometry alone forces (epsilon 1: the oracle refines nothing) another order
// gives the same elements and, converged, every surface within 1.5 % (at 0.9999 light left
// unshot in the drawers already moves some by 1.2 %). Not one discrete system exactly: at
// order 2 a quick link weighs its rays by the light of the shot, which differs with the
// order. Weighed by the kernel alone, as at order 1, the emitter variant at 4 and 8 threads
// agreed with the sequential solve within 0.013 %, but office-room's L1 error at epsilon
// 1e-4 grew from 0.47 to 0.54 %. Measured worst, surfaces over 1e-4 of the power: 0.77 %
// with the quick links' ratio at order 2, 1.12 % with its bias taken off (transfer.cpp).
// The variants test's fixed-mesh office therefore runs at order 1, where the system is one:
// 0.14 % at most over three reordered solves and six runs of emitter and transfer at 8
// threads (bench/configs/order.json).
TEST(ShootingOrder, FixedMeshAgreesAcrossOrders) {
  SolveOptions o;
  o.fresh_visibility = false;  // one discrete system in every order (fresh: 1-8 % apart)
  o.epsilon = 1;
  o.convergence = 0.99999;
  const auto paper = testing::Solve(MakeBuiltinScene("office-room"), o);
  o.order_seed = 3;
  const auto other = testing::Solve(MakeBuiltinScene("office-room"), o);
  EXPECT_EQ(other.stats.elements, paper.stats.elements);
  testing::ExpectFixedMeshAgrees(other.surfaces, paper.surfaces, 0.015,
                                 [](bool ok, const std::string& name, int c, double got, double want) {
                                   EXPECT_TRUE(ok) << name << " channel " << c << ": " << got
                                                   << " against " << want;
                                 });
}

// The Cornell box at order 3 on its fixed mesh: the tall block's front took 0.1601 in ten
// of sixteen shooting orders and 0.1882 (+17.5 %) in six. A floor triangle's quick link into
// it weighs its few rays by the floor's pushed light, which in some orders is not positive
// at any of them; every ray was blocked, and the link took its whole unoccluded transport as
// clear. Now the kernel alone weighs such rays.
TEST(ShootingOrder, CornellOrder3FixedMeshAgreesAcrossOrders) {
  SolveOptions o;
  o.fresh_visibility = false;  // the same rays in every order, as before the fix
  o.order = 3;
  o.epsilon = 1;
  o.convergence = 0.99999;
  const auto paper = testing::Solve(MakeBuiltinScene("cornell"), o);
  for (int seed = 1; seed <= 8; ++seed) {  // seeds 4 and 5 were among the six
    o.order_seed = seed;
    const auto other = testing::Solve(MakeBuiltinScene("cornell"), o);
    EXPECT_EQ(other.stats.elements, paper.stats.elements);
    // Measured after: every surface within 0.8 % over seeds 0-8 (the short block's left
    // face, green), the tall block's front within 0.1 %.
    testing::ExpectFixedMeshAgrees(
        other.surfaces, paper.surfaces, 0.02,
        [&](bool ok, const std::string& name, int c, double got, double want) {
          EXPECT_TRUE(ok) << name << " channel " << c << ", seed " << seed << ": " << got
                          << " against " << want;
        });
    EXPECT_NEAR(other.Get("tall-block.front").radiosity[0],
                paper.Get("tall-block.front").radiosity[0],
                0.01 * paper.Get("tall-block.front").radiosity[0])
        << "seed " << seed;
  }
}

}  // namespace
}  // namespace hrad
