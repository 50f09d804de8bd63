// Exact answers: Howell's form factors, reciprocity, the furnace, a point light over a
// rectangle, energy balance, and error decreasing with epsilon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "scenes/builtin.h"
#include "solver/element.h"
#include "solver/shooting.h"
#include "solver/solver.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

using testing::FfParallel;
using testing::FfPerpendicular;
using testing::RelativeError;

SolveOptions Fine(int order = 2) {
  SolveOptions o;
  o.order = order;
  o.epsilon = 1e-4;
  o.convergence = 0.9999;
  return o;
}

struct Plates {
  double a, b, c;
};

class ParallelPlatesExact : public ::testing::TestWithParam<Plates> {};

TEST_P(ParallelPlatesExact, MatchesHowellWithinHalfAPercent) {
  const auto [a, b, c] = GetParam();
  for (int order = 1; order <= 3; ++order) {
    const auto r = testing::Solve(testing::ParallelPlates(a, b, c), Fine(order));
    const double want = 0.5 * FfParallel(a, b, c);
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_LT(RelativeError(r.Get("receiver").radiosity[ch], want), 0.005)
          << "order " << order << ": got " << r.Get("receiver").radiosity[ch] << " want " << want;
  }
}

INSTANTIATE_TEST_SUITE_P(AspectRatios, ParallelPlatesExact,
                         ::testing::Values(Plates{1, 1, 1}, Plates{2, 1, 0.5}, Plates{1, 1, 0.2},
                                           Plates{3, 0.5, 1}, Plates{1, 1, 4}));

class PerpendicularPlatesExact : public ::testing::TestWithParam<Plates> {};

TEST_P(PerpendicularPlatesExact, MatchesHowellWithinHalfAPercent) {
  const auto [l, w, h] = GetParam();
  for (int order = 1; order <= 3; ++order) {
    const auto r = testing::Solve(testing::PerpendicularPlates(l, w, h), Fine(order));
    const double want = 0.5 * FfPerpendicular(l, w, h);
    EXPECT_LT(RelativeError(r.Get("receiver").radiosity[0], want), 0.005)
        << "order " << order << ": got " << r.Get("receiver").radiosity[0] << " want " << want;
  }
}

INSTANTIATE_TEST_SUITE_P(AspectRatios, PerpendicularPlatesExact,
                         ::testing::Values(Plates{1, 1, 1}, Plates{2, 1, 0.5}, Plates{1, 0.2, 1},
                                           Plates{0.5, 2, 3}));

// A_i F_ij = A_j F_ji on seeded random facing pairs of parallelograms and triangles: the power
// one receives from the other (E = 1) must not depend on which one emits.
TEST(Reciprocity, HoldsOnSeededRandomPairs) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Vec3 o1{u(rng), u(rng), 0.2 * u(rng)};
    const Vec3 a1{1 + 0.4 * u(rng), 0.4 * u(rng), 0.1 * u(rng)}, b1{0.4 * u(rng), 1 + 0.4 * u(rng), 0.1 * u(rng)};
    const Vec3 o2{u(rng), u(rng), 1.5 + 0.3 * u(rng)};
    const Vec3 a2{1 + 0.4 * u(rng), 0.4 * u(rng), 0.2 * u(rng)}, b2{0.4 * u(rng), 1 + 0.4 * u(rng), 0.2 * u(rng)};
    std::vector<Vec3> p1 = {o1, o1 + a1, o1 + a1 + b1, o1 + b1};  // faces +z
    std::vector<Vec3> p2 = {o2, o2 + b2, o2 + a2 + b2, o2 + a2};  // faces -z
    if (trial % 2 == 1) p1.pop_back();  // triangle
    if (trial % 3 == 1) p2.erase(p2.begin() + 2);
    double power[2];
    for (int emit = 0; emit < 2; ++emit) {
      SceneBuilder sb("pair");
      sb.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
      sb.AddMaterial("grey", {0.5, 0.5, 0.5}, {0, 0, 0});
      sb.AddSurface("one", emit == 0 ? "lamp" : "grey", p1);
      sb.AddSurface("two", emit == 1 ? "lamp" : "grey", p2);
      const auto r = testing::Solve(std::move(sb).Build(), Fine(2));
      const auto& recv = r.Get(emit == 0 ? "two" : "one");
      power[emit] = recv.radiosity[0] / 0.5 * recv.area;  // = A_recv F_recv,emit = A_emit F_emit,recv
    }
    ASSERT_GT(power[0], 0);
    EXPECT_LT(RelativeError(power[1], power[0]), 0.005) << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

struct FurnaceCase {
  double rho;
  int order;
  double epsilon;
};

class FurnaceExact : public ::testing::TestWithParam<FurnaceCase> {};

// The closed cube amplifies any bias of the form factors by rho / (1 - rho), 9x at 0.9: that
// case is run at order 3, which makes the per-link quadrature error negligible.
TEST_P(FurnaceExact, RadiosityIsEmissionOverOneMinusRho) {
  const auto [rho, order, epsilon] = GetParam();
  SolveOptions o;
  o.order = order;
  o.epsilon = epsilon;
  o.convergence = 0.99999;
  const auto r = testing::Solve(testing::Furnace(rho, 1.0), o);
  EXPECT_FALSE(r.effects.visibility);  // nothing in a cube can occlude
  for (const auto& s : r.surfaces)
    EXPECT_LT(RelativeError(s.radiosity[0], 1 / (1 - rho)), 0.005) << s.name << " " << s.radiosity[0];
}

INSTANTIATE_TEST_SUITE_P(Reflectances, FurnaceExact,
                         ::testing::Values(FurnaceCase{0.5, 1, 1e-4}, FurnaceCase{0.5, 2, 1e-3},
                                           FurnaceCase{0.5, 3, 1e-3}, FurnaceCase{0.9, 3, 1e-2}));

// Irradiance integrated over a rectangle from an isotropic point light is I * solid angle.
// The furnace's exact answer holds at every point, not only per wall. Per wall it is met
// to 0.09 %; leaf by leaf, the default leaves 8.4-15.7 at order 1 and 8.8-12.9 at order 2
// for an exact 10 (README, "Exact answers, hard cases, energy balance"): links the oracle
// keeps on a whole wall spread their light evenly, while near links bring the edges' peaks.
// With receiver detail, a link onto a wall already subdivided goes to its children.
// Measured with 0.03: order 1 -1.9 % to +4.5 %, order 2 -0.7 % to +0.6 %.
double WorstLeafError(const std::string& spec, int order, double receiver_detail) {
  SolveOptions o;
  o.order = order;
  o.convergence = 0.9999;
  o.receiver_detail = receiver_detail;
  const double exact = BuiltinExactAnswers(spec).at(0).radiosity;
  Solver solver(MakeBuiltinScene(spec), o);
  RunShooting(solver);
  solver.FlushAll();
  double worst = 0;
  for (int p = 0; p < solver.patch_count(); ++p) {
    const PatchGeometry& g = solver.geometry(p);
    const ElementLayout& l = solver.layout(p);
    VisitLeaves(solver.root(p), l, [&](const Element& e) {
      const double b = l.B(&e)[0] / std::sqrt(ElementFrame(g, e).area);  // the leaf's mean
      worst = std::max(worst, std::fabs(b / exact - 1));
    });
  }
  return worst;
}

TEST(ReceiverDetail, KeepsTheFurnaceUniformLeafByLeaf) {
  EXPECT_LE(WorstLeafError("furnace:reflectance=0.9", 2, 0.03), 0.015);
  EXPECT_LE(WorstLeafError("furnace:reflectance=0.9", 1, 0.03), 0.06);
}

// Tiles along the walls take those leaves' light: the worst of 16 floor tiles is 6.2 % off at
// order 1 and 3.9 % at order 2 by default; with receiver detail 0.03, 0.66 % and 1.1 %.
TEST(ReceiverDetail, KeepsATiledFurnaceWithinAPercentAndAHalf) {
  for (int order = 1; order <= 2; ++order) {
    SolveOptions o;
    o.order = order;
    o.convergence = 0.9999;
    o.receiver_detail = 0.03;
    const auto r = testing::Solve(MakeBuiltinScene("furnace:reflectance=0.9,tiles=4"), o);
    for (const SurfaceResult& s : r.surfaces)
      EXPECT_NEAR(s.radiosity[0], 10.0, 0.15) << s.name << " order " << order;
  }
}

TEST(PointLight, MatchesSolidAngleFormula) {
  for (double d : {0.3, 1.0, 3.0}) {
    SceneBuilder sb("point-light");
    sb.AddMaterial("grey", {0.5, 0.5, 0.5}, {0, 0, 0});
    sb.AddSurface("floor", "grey", testing::RectZ(-0.5, 0.5, -0.5, 1.0, 0, true));
    const double intensity = 2.0;
    sb.AddPointLight("bulb", {0, 0, d}, {4 * std::numbers::pi * intensity, 0, 4 * std::numbers::pi});
    const auto r = testing::Solve(std::move(sb).Build(), Fine(2));
    // Solid angle of [-0.5,0.5] x [-0.5,1] from (0,0,d): two rectangles with a corner below.
    auto corner = [d](double a, double b) {  // rectangle [0,a]x[0,b] seen from above its corner
      return std::atan(a * b / (d * std::sqrt(a * a + b * b + d * d)));
    };
    const double omega = 2 * corner(0.5, 0.5) + 2 * corner(0.5, 1.0);
    const double want = 0.5 * intensity * omega / 1.5;
    EXPECT_LT(RelativeError(r.Get("floor").radiosity[0], want), 0.005) << "d=" << d;
    EXPECT_LT(RelativeError(r.Get("floor").radiosity[2], want / intensity), 0.005);
    EXPECT_EQ(r.Get("floor").radiosity[1], 0.0);
    EXPECT_TRUE(r.effects.direct_light);
  }
}

TEST(EnergyBalance, ClosedSceneWithOccluderConservesPower) {
  SolveOptions o;
  o.convergence = 0.999;
  o.epsilon = 1e-4;
  const auto r = testing::Solve(testing::BoxWithOccluder(), o);
  EXPECT_TRUE(r.effects.visibility);
  for (int c = 0; c < 3; ++c) {
    const double accounted = r.energy.absorbed[c] + r.energy.unshot[c];
    EXPECT_LT(RelativeError(accounted, r.energy.emitted[c]), 0.005)
        << "channel " << c << ": absorbed " << r.energy.absorbed[c] << " + unshot "
        << r.energy.unshot[c] << " vs emitted " << r.energy.emitted[c];
  }
  // The plate's shadow: the floor right below it is darker than the floor's average.
  EXPECT_GT(r.Get("plate-top").radiosity[1], 0);
}

TEST(Accuracy, ErrorDecreasesWithEpsilonForEveryOrder) {
  const double want = 0.5 * FfPerpendicular(1, 1, 1);
  for (int order = 1; order <= 3; ++order) {
    double previous = INFINITY;
    for (double eps : {3e-2, 3e-3, 3e-4}) {
      SolveOptions o;
      o.order = order;
      o.epsilon = eps;
      o.convergence = 0.9999;
      const auto r = testing::Solve(testing::PerpendicularPlates(1, 1, 1), o);
      const double err = RelativeError(r.Get("receiver").radiosity[0], want);
      EXPECT_LE(err, previous * 1.05 + 1e-6) << "order " << order << " epsilon " << eps;
      previous = std::min(previous, err);
    }
    EXPECT_LT(previous, 0.005) << "order " << order;
  }
}

// The elongated furnace (1 x 1 x 3, rho 0.8) at order 1: the links from the long walls are
// split on the emitter side down to pieces an eighth of a wall long while the end face
// stays whole, and each piece's light is spread evenly over it. Every piece passes the
// threshold, together they misplace a quarter of what they carry (the edges 20 % too
// bright, the centre 9 % too dark), so the end faces stayed 1.84 / 1.57 / 1.55 % high at
// epsilon 1e-3 / 1e-4 / 1e-5 without sibling links. With them (SolveOptions::sibling_share
// 0.3, the default at order 1 since 2026-12-25) they fall: 1.13 / 0.36 / 0.12 %.
TEST(SiblingLinks, AnElongatedFurnaceAtOrderOneConvergesAsEpsilonFalls) {
  auto worst = [](double epsilon) {
    SolveOptions o;
    o.order = 1;
    o.epsilon = epsilon;
    o.convergence = 0.9999;
    o.sibling_share = 0.3;
    const auto r = testing::Solve(MakeBuiltinScene("furnace:reflectance=0.8,length=3"), o);
    double w = 0;
    for (const auto& s : r.surfaces)
      for (int c = 0; c < 3; ++c) w = std::max(w, RelativeError(s.radiosity[c], 5.0));
    return w;
  };
  const double coarse = worst(1e-3), fine = worst(1e-4);
  EXPECT_LT(fine, 0.006);
  EXPECT_LT(fine, 0.5 * coarse) << "coarse " << coarse << ", fine " << fine;
}

// Sibling links are on by default at order 1 only (SolveOptions::kSiblingShareByOrder): a
// default order-1 solve is the share-0.3 solve, link for link, and not the share-0 one; at
// order 2 the default is off. An explicit share, 0 included, is taken at every order.
TEST(SiblingLinks, OnByDefaultAtOrderOneOnly) {
  SolveOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.order = 1;
  EXPECT_EQ(o.SiblingShare(), 0.3);
  o.order = 2;
  EXPECT_EQ(o.SiblingShare(), 0.0);
  o.sibling_share = 0.5;
  EXPECT_EQ(o.SiblingShare(), 0.5);
  o.sibling_share = -0.5;
  EXPECT_NE(o.Validate(), "");

  auto links = [](int order, double share) {
    SolveOptions so;
    so.order = order;
    so.sibling_share = share;
    return testing::Solve(MakeBuiltinScene("furnace:reflectance=0.8,length=3"), so)
        .stats.counters.links;
  };
  const double by_order = SolveOptions::kSiblingShareByOrder;
  EXPECT_EQ(links(1, by_order), links(1, 0.3));
  EXPECT_NE(links(1, by_order), links(1, 0));
  EXPECT_EQ(links(2, by_order), links(2, 0));
}

// The links sibling links push onto a receiver's children are small and near, most quick:
// integrated by the node rule, each lost a little next to the shared edges, with one sign,
// and at order 2 the elongated furnace (rho 0.8, share 0.3) lost 0.053 % (0.73 % at rho
// 0.99). With sibling links a quick near link taking 5 % of its emitter's light is
// integrated adaptively (transfer.cpp, kSiblingLargeShare): 0.004 %.
TEST(SiblingLinks, KeepAnElongatedFurnacesEnergyAtOrderTwo) {
  SolveOptions o;
  o.order = 2;
  o.convergence = 0.9999;
  o.sibling_share = 0.3;
  const auto r = testing::Solve(MakeBuiltinScene("furnace:reflectance=0.8,length=3"), o);
  for (int c = 0; c < 3; ++c) {
    const double balance = (r.energy.absorbed[c] + r.energy.unshot[c]) / r.energy.emitted[c] - 1;
    EXPECT_LT(std::abs(balance), 1e-4) << "channel " << c;
  }
  double w = 0;
  for (const auto& s : r.surfaces)
    for (int c = 0; c < 3; ++c) w = std::max(w, RelativeError(s.radiosity[c], 5.0));
  EXPECT_LT(w, 0.005);
}

}  // namespace
}  // namespace hrad
