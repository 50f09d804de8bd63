// The patch grid finds exactly the patches whose boxes come within a radius of a point: the
// whole set or a subset of it (culling's area classes), each patch once, by its own index.
#include "solver/patch_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace hrad {
namespace {

// Boxes of very different sizes (a floor slab among chair legs), as in a furnished building.
std::vector<Bounds3> RandomBoxes(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> at(0, 40), size(0, 1);
  std::vector<Bounds3> boxes;
  for (int i = 0; i < n; ++i) {
    const Vec3 lo{at(rng), at(rng), 0.1 * at(rng)};
    const double s = i % 50 == 0 ? 20 * size(rng) : 0.3 * size(rng) * size(rng);
    Bounds3 b;
    b.Add(lo);
    b.Add(lo + Vec3{s, (i % 3) * s, 0.5 * s});  // some flat in y
    boxes.push_back(b);
  }
  return boxes;
}

double BoxDistance(const Vec3& p, const Bounds3& b) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double v = std::max({b.lo[a] - p[a], 0.0, p[a] - b.hi[a]});
    d2 += v * v;
  }
  return std::sqrt(d2);
}

TEST(PatchGrid, FindsExactlyTheBoxesWithinTheRadiusOfTheSubsetItHolds) {
  std::mt19937_64 rng(7);
  const std::vector<Bounds3> boxes = RandomBoxes(3000, rng);
  std::vector<int> subset;
  for (int i = 0; i < static_cast<int>(boxes.size()); ++i)
    if (i % 7 == 3 || i % 50 == 0) subset.push_back(i);
  std::vector<int> every(boxes.size());
  for (size_t k = 0; k < every.size(); ++k) every[k] = static_cast<int>(k);
  const PatchGrid all(boxes), part(boxes, subset);
  std::vector<uint32_t> stamp(boxes.size(), 0);
  uint32_t epoch = 0;
  std::uniform_real_distribution<double> at(-5, 45), radius(0, 12);
  for (int q = 0; q < 200; ++q) {
    const Vec3 p{at(rng), at(rng), 0.1 * at(rng)};
    const double r = q % 4 == 0 ? 0.01 * radius(rng) : radius(rng);
    for (const bool whole : {true, false}) {
      std::vector<int> found, expected;
      (whole ? all : part).Query(p, r, found, stamp, ++epoch);
      for (int i : whole ? every : subset)
        if (BoxDistance(p, boxes[i]) <= r) expected.push_back(i);
      std::sort(found.begin(), found.end());
      ASSERT_EQ(found, expected) << "query " << q << (whole ? " (whole set)" : " (subset)");
    }
  }
}

TEST(PatchGrid, AFilteredOutPatchIsOfferedAgainByTheNextQuery) {
  const std::vector<Bounds3> boxes = [] {
    std::mt19937_64 rng(3);
    return RandomBoxes(400, rng);
  }();
  const PatchGrid grid(boxes);
  std::vector<uint32_t> stamp(boxes.size(), 0);
  std::vector<int> found;
  grid.Query({20, 20, 2}, 100, found, stamp, 1, [](int id) { return id % 2 == 0; });
  EXPECT_EQ(found.size(), 200u);
  grid.Query({20, 20, 2}, 100, found, stamp, 1);  // the same epoch: only the odd ones are new
  EXPECT_EQ(found.size(), 400u);
}

}  // namespace
}  // namespace hrad
