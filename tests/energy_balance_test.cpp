// Closed scenes gain no energy and furnaces reach E / (1 - rho) at every order, however high
// rho; a varying emitter next to a shared edge delivers the power its polynomial carries.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "scenes/builtin.h"
#include "scenes/reference_form_factor.h"
#include "solver/quadrature.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

// (absorbed + unshot) / emitted - 1, worst channel.
double Gain(const EnergyAccount& e) {
  double worst = -INFINITY;
  for (int c = 0; c < 3; ++c)
    if (e.emitted[c] > 0) worst = std::max(worst, (e.absorbed[c] + e.unshot[c]) / e.emitted[c] - 1);
  return worst;
}

// The same, the worst channel the other way (most negative).
double Loss(const EnergyAccount& e) {
  double worst = INFINITY;
  for (int c = 0; c < 3; ++c)
    if (e.emitted[c] > 0) worst = std::min(worst, (e.absorbed[c] + e.unshot[c]) / e.emitted[c] - 1);
  return worst;
}

class ClosedFurnace : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

// Before: the unit cube at rho 0.9 came out +15 % at order 1 and gained 17 % energy (an
// internal emitter element's mean shot next to a shared edge misplaced a share of every
// link, all one way; 2 x 2 nodes misintegrated pairs one element apart by 1 %).
TEST_P(ClosedFurnace, EveryWallWithinAPercentAndNoEnergyGained) {
  const auto [spec, order] = GetParam();
  // Order 1 in the elongated box: the end walls stay 1.5-1.9 % bright at any epsilon (1e-3
  // to 1e-5 measured). Piecewise-constant receivers take each link's irradiance as flat;
  // next to a shared edge many links' gradients add up one way, which no per-link criterion
  // sees. Orders 2 and 3 represent the gradient and converge.
  const bool flat_limit = order == 1 && std::string(spec).find("length") != std::string::npos;
  const double tolerance = flat_limit ? 0.02 : 0.01;
  SolveOptions o;
  o.order = order;
  o.convergence = 0.9999;
  const auto r = testing::Solve(MakeBuiltinScene(spec), o);
  EXPECT_GE(r.stats.convergence, 0.9999);
  testing::ExpectNoEnergyGained(r.energy, std::string(spec) + " order " + std::to_string(order));
  for (const ExactRadiosity& want : BuiltinExactAnswers(spec))
    for (int c = 0; c < 3; ++c)
      EXPECT_LT(testing::RelativeError(r.Get(want.surface).radiosity[c], want.radiosity), tolerance)
          << spec << " order " << order << ": " << want.surface << " "
          << r.Get(want.surface).radiosity[c] << " want " << want.radiosity;
}

INSTANTIATE_TEST_SUITE_P(
    Reflectances, ClosedFurnace,
    ::testing::Combine(::testing::Values("furnace:reflectance=0.5", "furnace:reflectance=0.9",
                                         "furnace:reflectance=0.8,length=3",
                                         "furnace:reflectance=0.99"),
                       ::testing::Values(1, 2, 3)),
    [](const auto& p) {
      std::string name = std::get<0>(p.param);
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name + "_order" + std::to_string(std::get<1>(p.param));
    });

// At epsilon 1 every link is quick (no oracle), so the node rule integrates each wall's light
// into its neighbours; next to a shared edge its error has one sign on every link, and at
// high reflectance it adds up. Before: the elongated box gained 3.4-4.3 % at reflectance
// 0.95 and order 2 (by shooting order), 23 % at 0.99 and order 1, 5-6 % at 0.99 and order 3.
// Now a quick link taking a large share of its emitter's light is integrated adaptively.
// At epsilon 1 every link is quick. Nothing gained, and nothing lost either (1e-4). When a
// quick link took its emitter's mean, order 3 lost 0.2-4.0 % of the emitted power in 8 of
// these 9 cases: the walls' light varies most next to the edges they share, where the links
// take a large share of it. Now what varies about it is integrated over the emitter's own
// nodes (Gather).
TEST(ClosedScenes, CoarsestToleranceBalancesInAnyShootingOrder) {
  for (const char* spec : {"furnace:reflectance=0.95,length=3", "furnace:reflectance=0.99,length=3",
                           "furnace:reflectance=0.99"})
    for (int order = 1; order <= 3; ++order)
      for (int seed = 0; seed <= 2; ++seed) {
        SolveOptions o;
        o.order = order;
        o.epsilon = 1;
        o.convergence = 0.99999;
        o.order_seed = seed;
        const auto r = testing::Solve(MakeBuiltinScene(spec), o);
        const std::string what =
            std::string(spec) + " order " + std::to_string(order) + " seed " + std::to_string(seed);
        testing::ExpectNoEnergyGained(r.energy, what);
        EXPECT_GE(Loss(r.energy), -1e-4) << what;
      }
}

// With an occluder, visibility is estimated from rays: unbiased, but each partly blocked
// link carries its estimate's noise, so the balance is met to what that noise allows
// (measured: within 7.5e-4 at epsilon 1e-3, 2.5e-4 at 1e-4), not to float rounding.
TEST(ClosedScenes, BoxWithOccluderBalancesToItsVisibilityNoise) {
  for (int order = 1; order <= 3; ++order) {
    SolveOptions o;
    o.order = order;
    o.convergence = 0.9999;
    const auto r = testing::Solve(testing::BoxWithOccluder(), o);
    testing::ExpectNoEnergyGained(r.energy, "order " + std::to_string(order));
    EXPECT_GE(Loss(r.energy), -1.5e-3) << "order " << order;
  }
}

// At order 1 a quick far link on an emitter element with detail below it shoots the
// detail's shape (PairSamples::leafy), and visibility takes its own blocked share of that
// detail. It shot the element's constant: the receivers that see its bright part most took
// too little, with one sign, and sibling links put most quick links on finely meshed
// receivers, which are those. With sibling links (share 0.3) these rooms lost 0.36 %
// (touching-boxes), 0.40 % (slivers) and 0.66 % (coplanar-overlap; a wall element half
// behind a poster hid as much of its light from the room as of its area, though the half
// behind was dark); now 0.005 / 0.019 / 0.12 %.
TEST(ClosedScenes, OrderOneQuickLinksShootTheEmittersDetail) {
  for (const char* spec : {"touching-boxes", "slivers", "coplanar-overlap"}) {
    SolveOptions o;
    o.order = 1;
    o.convergence = 0.9999;
    o.sibling_share = 0.3;
    const auto r = testing::Solve(MakeBuiltinScene(spec), o);
    testing::ExpectNoEnergyGained(r.energy, spec);
    EXPECT_GE(Loss(r.energy), -2e-3) << spec;
  }
}

// The furnished box (rho 0.9): visibility drawn afresh at every shot of an emitter (the
// default, SolveOptions::fresh_visibility) against frozen draws, which repeat each link's
// few-ray error at every bounce. At epsilon 1 (every link quick, 8 rays), measured
// 2026-12-24, the worst channel: frozen -21.5 / -19.8 / -17.9 % at orders 1-3 (over twelve
// seeds of the hash, order 1 ranged -19.5 to +3.4 %), fresh -9.8 / -8.4 / -6.2 %; the lamp's
// first shot, which carries most of the light, casts draw 0 either way, so its noise stays.
// Since the quick links' share lost its bias (below), fresh -0.003 / -0.016 / 0.000 % at
// orders 1-3, frozen -5.0 % at order 1 (2026-12-25): fresh draws balance to rounding, so "no
// gain" is the solver's usual 1e-4, and the loss is held to 0.1 %.
//
// A quick link's clear share from its 8 rays was the clear rays' kernel-weighted sum over all
// the rays' (a ratio, biased by O(1 / n): next to a contact the nearest pairs carry the
// transport and few rays reach them). Over the 165,644 quick links of the furnished box at
// epsilon 1 that bias had one sign: it lost 9.8 % of the emitted power at order 1 (worst
// channel, convergence 0.99), and 2.7 % at reflectance 0.99 and the default epsilon. At order
// 1 the blocked rays' mean kernel against the node rule's is unbiased: measured -0.003 %
// (2026-12-25). At orders 2 and 3, weighed by the light, the ratio less the bias the
// kernel-weighted ratio of the same rays shows against that share: -10.8 / -9.1 % before,
// -0.016 / 0.000 % after (orders 2 / 3, worst channel; 2026-12-25).
//
// At the default epsilon (convergence 0.999) the balance, worst channel: frozen +0.33 /
// +0.38 / +0.64 % gained, fresh -0.05 / -0.01 / +0.13 % (order 3, 10 s, not run here).
TEST(ClosedScenes, FreshVisibilityDrawsKeepTheFurnishedBoxsEnergy) {
  for (int order = 1; order <= 3; ++order) {
    SolveOptions o;
    o.order = order;
    o.epsilon = 1;
    o.convergence = 0.99;
    o.fresh_visibility = false;
    const auto frozen = testing::Solve(MakeBuiltinScene("furnished-box"), o);
    o.fresh_visibility = true;
    const auto fresh = testing::Solve(MakeBuiltinScene("furnished-box"), o);
    EXPECT_GT(Loss(fresh.energy), Loss(frozen.energy) + 0.02) << "epsilon 1, order " << order;
    testing::ExpectNoEnergyGained(fresh.energy, "epsilon 1, order " + std::to_string(order));
    EXPECT_GE(Loss(fresh.energy), -1e-3) << "epsilon 1, order " << order;
  }
  for (int order = 1; order <= 2; ++order) {
    SolveOptions o;
    o.order = order;
    const auto r = testing::Solve(MakeBuiltinScene("furnished-box"), o);
    EXPECT_LE(Gain(r.energy), 1e-4) << "default epsilon, order " << order;
    EXPECT_GE(Loss(r.energy), -0.01) << "default epsilon, order " << order;
  }
}

// A rug modelled in the floor's very plane: neither hides the other, so before the repair the
// light reaching the rug was counted on the floor beneath it too (+9.3 % of the emitted power here, at every order; the
// SPLASH-2 room's rug gained +0.8 %). SceneBuilder now lifts the smaller surface off the
// plane with a warning, and no energy is gained. Some is lost (1.0-1.5 %, falling with the
// order): floor elements straddling the rug's edge spread the light of their visible part
// over the part beneath the rug, which sends it into the rug's back.
TEST(ClosedScenes, CoplanarRugIsLiftedAndGainsNoEnergy) {
  SceneBuilder sb("box-rug");
  sb.AddMaterial("lamp", {0.3, 0.3, 0.3}, {1, 1, 1});  // not black: every receiver counts
  sb.AddMaterial("wall", {0.5, 0.5, 0.5}, {0, 0, 0});
  sb.AddSurface("floor", "wall", testing::RectZ(0, 1, 0, 1, 0, true));
  sb.AddSurface("rug", "wall", testing::RectZ(0.2, 0.7, 0.3, 0.8, 0, true));
  sb.AddSurface("ceiling", "lamp", testing::RectZ(0, 1, 0, 1, 1, false));
  sb.AddSurface("front", "wall", {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  sb.AddSurface("back", "wall", {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}});
  sb.AddSurface("left", "wall", {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}});
  sb.AddSurface("right", "wall", {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}});
  Scene scene = std::move(sb).Build();
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_EQ(scene.warnings[0].kind, "coplanar-overlap");
  EXPECT_NE(scene.warnings[0].message.find("'rug' overlaps 'floor'"), std::string::npos)
      << scene.warnings[0].message;
  for (int order = 1; order <= 3; ++order) {
    SolveOptions o;
    o.order = order;
    o.convergence = 0.9999;
    const auto r = testing::Solve(scene, o);
    EXPECT_LE(Gain(r.energy), 1e-4) << "order " << order;
    EXPECT_GE(Gain(r.energy), -0.02) << "order " << order;
  }
}

// The conservation account (Solver::SettleShot): a shot's excess is owed only where it takes
// absorbed + unshot above what was emitted; what a surface owes is taken from its next shot,
// each channel scaled evenly (every level, the leaves too), and what its light cannot cover
// stays owed, counted in the energy account.
TEST(Conservation, ADebtIsOwedOnlyPastWhatWasEmittedAndRepaidFromTheNextShot) {
  Solver s(testing::Furnace(0.5, 1), SolveOptions{});
  const int e = 0;
  const ElementLayout& l = s.layout(e);
  Element* root = s.root(e);
  Subdivide(root, s.geometry(e).shape, l, s.allocator());
  Subdivide(l.Child(root, 2), s.geometry(e).shape, l, s.allocator());
  TransferContext ctx;
  ctx.allocator = &s.allocator();
  s.Initialize(ctx);  // closed, no point light: the account starts at 0
  auto expect_rgb = [](const Rgb& got, const Rgb& want, const char* what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-6) << what << " channel " << c;
  };
  // 0.1 W short, then 0.25 W over: 0.15 W past the account.
  expect_rgb(s.SettleShot({1, 1, 1}, {0.9, 0.9, 0.9}), {0, 0, 0}, "a shortfall");
  expect_rgb(s.SettleShot({1, 1, 1}, {1.25, 1.25, 1.25}), {0.15, 0.15, 0.15}, "past it");
  // The account stands at 0 now: the next excess is owed whole, one channel alone too.
  expect_rgb(s.SettleShot({2, 1, 1}, {2.05, 1, 0.5}), {0.05, 0, 0}, "at 0");
  // Channel 2 is 0.5 W short since: room for 0.3 W more.
  expect_rgb(s.SettleShot({1, 1, 1}, {1.3, 1.3, 1.3}), {0.3, 0.3, 0}, "with room");

  const double area = s.geometry(e).area;  // emission 1: 1 W per channel unshot
  s.Owe(e, {0.3, 0, 0.6});
  s.RepayDebt(e, root);
  expect_rgb(s.UnshotPowerRgb(e, root), {0.7, 1, 0.4}, "after repaying");
  expect_rgb(s.owed(e), {0, 0, 0}, "owed after repaying");
  // Every element holds the scaled emission, constant: phi_0's coefficient alone, and the
  // root's unshot energy is its leaves'.
  std::vector<const Element*> stack = {root};
  double leaf_energy = 0;
  int leaves = 0;
  while (!stack.empty()) {
    const Element* x = stack.back();
    stack.pop_back();
    const float* u = l.Unshot(x);
    const double a = ElementFrame(s.geometry(e), *x).area;
    EXPECT_NEAR(u[0] / std::sqrt(a), 0.7 / area, 1e-6);
    EXPECT_NEAR(u[l.count()] / std::sqrt(a), 1 / area, 1e-6);
    EXPECT_NEAR(u[2 * l.count()] / std::sqrt(a), 0.4 / area, 1e-6);
    if (x->IsLeaf()) {
      ++leaves;
      leaf_energy += SquaredNorm(u, 3 * l.count());
    } else {
      for (int c = 0; c < kChildren; ++c) stack.push_back(l.Child(x, c));
    }
  }
  EXPECT_EQ(leaves, 7);
  EXPECT_NEAR(root->unshot_energy, leaf_energy, 1e-6 * leaf_energy);
  // More than its light: all of channel 0 goes, the rest stays owed, and the account counts
  // it against the unshot light.
  const double unshot_before = s.Energy().unshot[0];
  s.Owe(e, {2, 0, 0});
  s.RepayDebt(e, root);
  expect_rgb(s.UnshotPowerRgb(e, root), {0, 1, 0.4}, "after repaying in part");
  expect_rgb(s.owed(e), {1.3, 0, 0}, "owed after repaying in part");
  const EnergyAccount account = s.Energy();
  EXPECT_NEAR(account.unshot[0], unshot_before - 2, 1e-6);
  EXPECT_EQ(account.debts, 2);
  expect_rgb(account.overdelivered, {2.3, 0, 0.6}, "overdelivered");
  expect_rgb(account.owed, {1.3, 0, 0}, "owed");
}

// One transfer of patch e's unshot radiosity onto patch r, after setting it (every channel)
// to profile(s) over e's root, projected onto the basis (exact for a linear profile).
// Returns the transfer's context: what arrived, how many links were quick.
template <typename Profile>
TransferContext TransferProfile(Solver& solver, int e, int r, Profile profile) {
  TransferContext ctx;
  ctx.allocator = &solver.allocator();
  solver.Initialize(ctx);
  const ElementLayout& l = solver.layout(e);
  const int n = l.count();
  const std::vector<QuadPoint> rule = GaussSquareRule(5);
  float* u = l.Unshot(solver.root(e));
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j < n; ++j) {
      double v = 0;
      for (const QuadPoint& q : rule) {
        double psi[kMaxBasis];
        l.basis().Evaluate(q.s, q.t, psi);
        v += q.w * psi[j] * profile(q.s);
      }
      u[c * n + j] = static_cast<float>(v * std::sqrt(solver.geometry(e).area));
    }
  solver.root(e)->unshot_energy = static_cast<float>(SquaredNorm(u, 3 * n));
  solver.Transfer(e, solver.root(e), r, solver.root(r), ctx);
  return ctx;
}

// The power patch e's profile sends onto patch r: the integral over e of profile(s) times
// the exact form factor from the point to r, 8 x 8 cells of 5 x 5 Gauss points.
template <typename Profile>
double DeliveredPower(const Solver& solver, int e, int r, Profile profile) {
  const PatchGeometry& g = solver.geometry(e);
  const PatchGeometry& gr = solver.geometry(r);
  const ConvexPolygon receiver{
      {gr.origin, gr.origin + gr.edge_u, gr.origin + gr.edge_u + gr.edge_v, gr.origin + gr.edge_v}};
  const std::vector<QuadPoint> rule = GaussSquareRule(5);
  double want = 0;
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b)
      for (const QuadPoint& q : rule) {
        const double ss = (a + q.s) / 8, tt = (b + q.t) / 8;
        want += q.w / 64 * g.area * profile(ss) *
                VisibleFormFactor(g.Point(ss, tt), g.normal, receiver, {});
      }
  return want;
}

// One transfer from an emitter whose unshot radiosity varies linearly across it, into the
// plate it meets at right angles. Before, the near field weighed each cell of the emitter
// by its mean: +5.6 % when the emitter is dark at the shared edge, -2.9 % when bright.
TEST(NearField, LinearEmitterNextToASharedEdgeDeliversItsPower) {
  for (int order = 2; order <= 3; ++order)
    for (int toward : {0, 1}) {  // bright away from the edge, or at it
      SolveOptions o;
      o.order = order;
      Solver s(testing::PerpendicularPlates(1, 1, 1), o);
      const int e = 0, r = 1;
      // dB(s, t) = 2 s or 2 (1 - s), s away from the shared edge: exact in the basis.
      auto profile = [toward](double x) { return toward ? 2 * (1 - x) : 2 * x; };
      const TransferContext ctx = TransferProfile(s, e, r, profile);
      const double want = DeliveredPower(s, e, r, profile);
      EXPECT_LT(testing::RelativeError(ctx.incident[0], want), 0.001)
          << "order " << order << (toward ? ", bright at the edge" : ", dark at the edge")
          << ": " << ctx.incident[0] << " want " << want;
    }
}

// A quick near link (no oracle: its whole transport is below a tenth of the threshold) from
// a large emitter whose light varies linearly up it, onto a small receiver at its foot, 0.1,
// 0.3 or 0.6 in front of it. Before, the link took the emitter's mean, whatever the receiver
// saw most of: +97 / +26 / -2.0 % when the emitter is dark at the bottom, -33 / -17 / +2.1 %
// when bright there (orders 2 and 3), the same sign on every link alike. Now each receiver
// node weighs the emitter's nodes by the kernel from it: order 2 -25 / -4.0 / +0.7 % and
// +8.7 / +2.6 / -0.7 %, order 3 +8.8 / +1.4 / +0.03 % and -3.0 / -0.9 / -0.03 %. Closer
// than the nodes' spacing (a third of the emitter) the kernel peaks between them.
TEST(QuickLinks, AVaryingEmitterDeliversWhatTheReceiverSeesOfIt) {
  for (int order = 2; order <= 3; ++order)
    for (int bright_low : {0, 1})
      for (const auto& [y0, tolerance] : {std::pair{0.1, 0.3}, std::pair{0.3, 0.05}, std::pair{0.6, 0.01}}) {
        SceneBuilder sb("quick");
        sb.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
        sb.AddMaterial("grey", {0.5, 0.5, 0.5}, {0, 0, 0});
        // The emitter stands in y = 0 facing +y, s running up it; the receiver lies at its foot.
        sb.AddSurface("emitter", "lamp", {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
        sb.AddSurface("receiver", "grey", testing::RectZ(0.45, 0.55, y0, y0 + 0.1, 0, true));
        SolveOptions o;
        o.order = order;
        o.epsilon = 1;  // every link quick
        Solver s(std::move(sb).Build(), o);
        const int e = 0, r = 1;
        auto profile = [bright_low](double x) { return bright_low ? 2 * (1 - x) : 2 * x; };
        const TransferContext ctx = TransferProfile(s, e, r, profile);
        ASSERT_EQ(ctx.counters.quick_links, 1) << "order " << order;
        const double want = DeliveredPower(s, e, r, profile);
        EXPECT_LT(testing::RelativeError(ctx.incident[0], want), tolerance)
            << "order " << order << (bright_low ? ", bright at the bottom" : ", dark there")
            << ", receiver from y = " << y0 << ": " << ctx.incident[0] << " want " << want;
      }
}

// Thousands of tiny emitters tile the ceiling; every link from a wall to a tile is quick.
// The walls are brightest at the top, next to the tiles that see them most: taking each
// wall's mean, order 2 lost 0.31 % (n = 24) and order 3 0.61 % (n = 32) at convergence
// 0.99 (n = 64, order 2: 1.78 %). Now within 0.03 %.
TEST(QuickLinks, ManyTinyEmittersLoseNoEnergyAtHigherOrders) {
  for (const auto& [spec, order] : {std::pair{"tiny-emitters:n=24", 2}, std::pair{"tiny-emitters:n=32", 3}}) {
    SolveOptions o;
    o.order = order;
    o.convergence = 0.99;
    const auto r = testing::Solve(MakeBuiltinScene(spec), o);
    testing::ExpectNoEnergyGained(r.energy, std::string(spec) + " order " + std::to_string(order));
    EXPECT_GE(Loss(r.energy), -1e-3) << spec << " order " << order;
  }
}

}  // namespace
}  // namespace hrad
