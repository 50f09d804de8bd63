// The sorted list of surfaces by unshot power: the largest first, its total, and the
// surfaces above a floor, against a brute-force scan over random updates.
#include "solver/sorted_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace hrad {
namespace {

TEST(SortedList, KeepsTheLargestOnTopAndTheTotal) {
  SortedList list(5);
  EXPECT_EQ(list.Top(), 0);  // all zero: ties go to the smaller id
  list.Update(3, 2.0);
  list.Update(1, 5.0);
  list.Update(4, 5.0);
  EXPECT_EQ(list.Top(), 1);
  EXPECT_EQ(list.TopKey(), 5.0);
  EXPECT_DOUBLE_EQ(list.Total(), 12.0);
  list.Update(1, 0.5);
  EXPECT_EQ(list.Top(), 4);
  EXPECT_DOUBLE_EQ(list.Total(), 7.5);
}

TEST(SortedList, CollectAtLeastMatchesAScan) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> key(0, 1);
  SortedList list(200);
  std::vector<double> keys(200, 0.0);
  std::vector<int> got;
  for (int step = 0; step < 2000; ++step) {
    const int id = static_cast<int>(rng() % 200);
    keys[id] = step % 7 == 0 ? 0.0 : std::pow(key(rng), 3);
    list.Update(id, keys[id]);
    const double top = *std::max_element(keys.begin(), keys.end());
    ASSERT_EQ(list.TopKey(), top);
    const double floor = (step % 3 + 1) * 0.25 * top;
    std::vector<int> want;
    for (int i = 0; i < 200; ++i)
      if (keys[i] >= floor) want.push_back(i);
    list.CollectAtLeast(floor, &got);
    ASSERT_EQ(got, want) << "step " << step;
  }
  list.CollectAtLeast(2.0, &got);  // above everything
  EXPECT_TRUE(got.empty());
}

}  // namespace
}  // namespace hrad
