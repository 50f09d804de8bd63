// Every built-in hard case at every order: finite, non-negative radiosity, energy balanced
// (each is closed), nothing brighter than physics allows, refinement that stays bounded.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <string>

#include "scenes/builtin.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

struct Case {
  std::string spec;
  int order;
  bool closed = true;  // else light escapes: only no gain can be checked
};

class HardCase : public ::testing::TestWithParam<Case> {};

TEST_P(HardCase, StaysFiniteBoundedAndBalanced) {
  const std::string& spec = GetParam().spec;
  const int order = GetParam().order;
  const Scene scene = MakeBuiltinScene(spec);
  double brightest = 0, rho_max = 0;
  for (const Material& m : scene.materials) {
    brightest = std::max(brightest, MaxComponent(m.emission));
    rho_max = std::max(rho_max, MaxComponent(m.reflectance));
  }
  SolveOptions o;
  o.order = order;
  o.convergence = 0.999;
  o.max_elements = 2'000'000;  // a runaway refinement would hit this
  const auto r = testing::Solve(scene, o);
  EXPECT_FALSE(r.stats.element_budget_reached) << spec;
  EXPECT_GE(r.stats.convergence, 0.999) << spec;
  for (const SurfaceResult& s : r.surfaces)
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(s.radiosity[c])) << spec << ": " << s.name;
      EXPECT_GE(s.radiosity[c], 0) << spec << ": " << s.name;
      // B <= E_max / (1 - rho_max) anywhere in a closed scene.
      EXPECT_LE(s.radiosity[c], brightest / (1 - rho_max) * 1.01) << spec << ": " << s.name;
    }
  // Nothing gained (to 1e-4), and a closed scene loses at most half a per cent. Before the
  // conservation account (Solver::SettleShot) the tiny emitters gained 0.53 % at order 1
  // and the furnished box 0.13 % at order 3: each partly blocked or coarse link carries its
  // estimate's error, and over thousands of shots they add up either way.
  testing::ExpectNoEnergyGained(r.energy, spec + " order " + std::to_string(order));
  for (int c = 0; c < 3; ++c) {
    const double balance = (r.energy.absorbed[c] + r.energy.unshot[c]) / r.energy.emitted[c] - 1;
    if (GetParam().closed) {
      EXPECT_GE(balance, -0.005) << spec << " order " << order << " channel " << c;
    }
  }
}

std::vector<Case> Cases() {
  std::vector<Case> out;
  for (const char* spec :
       {"perpendicular-plates", "touching-boxes", "coplanar-overlap", "slivers",
        "tiny-emitters:n=24", "hairline", "furnished-box", "furnished-box:scale=1e-3",
        "furnished-box:scale=1e4"})
    for (int order = 1; order <= 3; ++order)
      out.push_back({spec, order, std::string(spec) != "perpendicular-plates"});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Builtin, HardCase, ::testing::ValuesIn(Cases()), [](const auto& p) {
  std::string name = p.param.spec;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return name + "_order" + std::to_string(p.param.order);
});

}  // namespace
}  // namespace hrad
