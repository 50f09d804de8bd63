// Shadowed exact answers: the receiver of occluded-plates against the reference cubature at
// every order, at the default epsilon and as epsilon falls, and the same answer at any scale.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "scenes/builtin.h"
#include "tests/test_scenes.h"

namespace hrad {
namespace {

double SolvedReceiver(const std::string& spec, int order, double epsilon, int64_t seed = 0) {
  SolveOptions o;
  o.order = order;
  o.epsilon = epsilon;
  o.convergence = 0.9999;
  o.visibility_seed = seed;
  return testing::Solve(MakeBuiltinScene(spec), o).Get("receiver").radiosity[0];
}

class OccludedPlates : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

// Before partly blocked links were gathered with rays that did not decide them, the
// centred square came out +3.7 % at order 2 and +10 % at epsilon 1e-6 (a shadow missed by
// the first look was kept, and the finer the mesh the more links kept one); a fixed order of
// strata then sampled a lattice and left the offset square 0.14 % low at any epsilon.
// At the default epsilon the answer is as good as the rays' noise: each link kept errs by
// less than the threshold, and the threshold is about 1 % of the receiver's light here. Over
// seven seeds of the hash the worst case came out 0.1-2.5 % off (the strip and the pair at
// order 3); as epsilon falls the noise falls with it.
TEST_P(OccludedPlates, WithinThreePercentAtTheDefaultAndATenthAsEpsilonFalls) {
  const auto [occluder, order] = GetParam();
  const std::string spec = std::string("occluded-plates:occluder=") + occluder;
  const ExactRadiosity want = BuiltinExactAnswers(spec)[0];
  ASSERT_EQ(want.surface, "receiver");
  ASSERT_LT(want.error, 1e-4 * want.radiosity);
  const double coarse = SolvedReceiver(spec, order, 1e-3);
  const double fine = SolvedReceiver(spec, order, 1e-6);
  EXPECT_LT(testing::RelativeError(coarse, want.radiosity), 0.03)
      << "epsilon 1e-3: got " << coarse << " want " << want.radiosity;
  EXPECT_LT(testing::RelativeError(fine, want.radiosity), 0.001 + want.error / want.radiosity)
      << "epsilon 1e-6: got " << fine << " want " << want.radiosity;
}

INSTANTIATE_TEST_SUITE_P(
    EveryOrder, OccludedPlates,
    ::testing::Combine(::testing::Values("centred", "offset", "strip", "pair", "tilted", "touching"),
                       ::testing::Values(1, 2, 3)),
    [](const auto& p) {
      return std::string(std::get<0>(p.param)) + "_order" + std::to_string(std::get<1>(p.param));
    });

// The rays' noise at the default epsilon, over visibility seeds (each another equally likely
// draw of every ray). Links the first look took as clear or hidden were gathered with 16 rays
// whatever they carried, and at the edge of an umbra such links (truly 3-8 % visible) carry
// several thresholds each: the root mean square error over these eight seeds was 0.6-1.3 %
// at order 3 (one seed 2.9 % off). Now each gets rays enough for what it carries
// (kGatherNoise in transfer.cpp).
TEST(OccludedPlates, TheRaysNoiseStaysSmallAtTheDefaultEpsilon) {
  for (const char* occluder : {"strip", "pair", "offset"}) {
    const std::string spec = std::string("occluded-plates:occluder=") + occluder;
    const ExactRadiosity want = BuiltinExactAnswers(spec)[0];
    for (int order = 2; order <= 3; ++order) {
      double sum2 = 0, worst = 0;
      constexpr int kSeeds = 8;
      for (int seed = 0; seed < kSeeds; ++seed) {
        const double e = testing::RelativeError(SolvedReceiver(spec, order, 1e-3, seed), want.radiosity);
        sum2 += e * e;
        worst = std::max(worst, e);
      }
      const double rms = std::sqrt(sum2 / kSeeds);
      EXPECT_LT(rms, 0.005) << occluder << ", order " << order << ": worst seed " << worst;
      EXPECT_LT(worst, 0.01) << occluder << ", order " << order << ": root mean square " << rms;
    }
  }
}

// A grille of eight bars close above the receiver: shadow stripes as far apart as a
// refined element's nodes. Rays cast from the receiver's nodes saw each stripe whole or not
// at all, the same way at every link onto an element, and the answer stopped converging:
// 0.24 % off at order 1 and 0.28 % at order 3 at epsilon 1e-5 (0.31 % and 0.11 % at 1e-4).
// Now they leave from points jittered over each node's cell (DenseVisibility).
TEST(OccludedPlates, GrilleConvergesAtEveryOrder) {
  const std::string spec = "occluded-plates:occluder=grille";
  const ExactRadiosity want = BuiltinExactAnswers(spec)[0];
  ASSERT_LT(want.error, 1e-4 * want.radiosity);
  for (int order = 1; order <= 3; ++order) {
    const double coarse = SolvedReceiver(spec, order, 1e-3);
    const double fine = SolvedReceiver(spec, order, 1e-5);
    EXPECT_LT(testing::RelativeError(coarse, want.radiosity), 0.03)
        << "order " << order << ", epsilon 1e-3: got " << coarse << " want " << want.radiosity;
    EXPECT_LT(testing::RelativeError(fine, want.radiosity), 0.001 + want.error / want.radiosity)
        << "order " << order << ", epsilon 1e-5: got " << fine << " want " << want.radiosity;
  }
}

// Tolerances relative to the scene's size: the same answer at 1e-3 and 1e4 m.
TEST(OccludedPlates, ScaleDoesNotChangeTheAnswer) {
  for (int order = 1; order <= 3; ++order) {
    const double one = SolvedReceiver("occluded-plates:occluder=offset", order, 1e-3);
    for (const char* scale : {"1e-3", "1e4"}) {
      const double other = SolvedReceiver(
          std::string("occluded-plates:occluder=offset,scale=") + scale, order, 1e-3);
      EXPECT_LT(testing::RelativeError(other, one), 0.001)
          << "order " << order << ", scale " << scale << ": " << other << " against " << one;
    }
  }
}

}  // namespace
}  // namespace hrad
