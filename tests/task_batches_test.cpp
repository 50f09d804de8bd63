// The transfer level's task batches (variants/task_manager.h): the size rule, and what a run
// with them does against one without: the same transfers and answer, in fewer visits to the
// task manager where transfers are small.
#include "variants/task_batches.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/hrad_command.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using testing::Hrad;
using testing::ReadJson;

TEST(TaskBatches, SizedSoThatAVisitCostsAGrainOfItsWork) {
  // A visit of 100 cycles, transfers of 10, grain 20: 20 x 100 / 10 = 200 of them, within
  // half a fair share of 1,000 queued on 2 workers (250).
  EXPECT_EQ(TaskBatchSize(1000, 2, 100, 10, 20), 200);
  // At the default grain (100) the fair share binds.
  EXPECT_EQ(TaskBatchSize(1000, 2, 100, 10), 250);
  // Transfers of 35 cycles: ceil(100 x 100 / 35) = 286, past the largest batch.
  EXPECT_EQ(TaskBatchSize(100000, 2, 100, 35), kMaxTaskBatch);
  EXPECT_EQ(TaskBatchSize(100000, 2, 100, 50), 200);
  // Half a fair share bounds it: 40 queued on 4 workers take 5 at most.
  EXPECT_EQ(TaskBatchSize(40, 4, 100, 10), 5);
  // Transfers far larger than a visit: one at a time, as the paper's task manager.
  EXPECT_EQ(TaskBatchSize(1000, 2, 100, 1e6), 1);
  // Nothing measured yet, or too few queued to share: one.
  EXPECT_EQ(TaskBatchSize(1000, 2, 0, 10), 1);
  EXPECT_EQ(TaskBatchSize(1000, 2, 100, 0), 1);
  EXPECT_EQ(TaskBatchSize(3, 2, 100, 10), 1);
  EXPECT_EQ(TaskBatchSize(1, 1, 100, 10), 1);
  EXPECT_EQ(TaskBatchSize(0, 2, 100, 10), 1);
  // Another grain: a visit at most a fifth of its work, 5 x 100 / 10 = 50.
  EXPECT_EQ(TaskBatchSize(1000, 2, 100, 10, 5), 50);
}

int64_t TaskManagerAcquisitions(const nlohmann::json& run) {
  for (const nlohmann::json& l : run["locks"])
    if (l["class"] == "task_manager") return l["acquisitions"].get<int64_t>();
  return -1;
}

// A furnished room's many small transfers (a few microseconds each) on two workers: with
// batches the task manager is visited far less often than twice a transfer, and the run
// does the same work as without (the shots and mesh within the concurrent runs' spread).
// The batched run asks for a grain of 1000: at the default 100 the sizes follow measured
// costs, and on a loaded machine (a test beside it) visits are cheap, uncontended, and one
// or two transfers each are what the rule wants (1.1 M sections for 1.1 M transfers seen).
TEST(TaskBatches, FewerVisitsForTheSameWork) {
  const fs::path dir = fs::path(::testing::TempDir()) / "task_batches";
  fs::create_directories(dir);
  const std::string solve =
      "solve office-floor:furnished=1,rooms=1 --order 1 --epsilon 1e-2 --convergence 0.9 "
      "--variant transfer --threads 2 -q --json ";
  nlohmann::json on, off;
  for (const bool batches : {true, false}) {
    const fs::path out = dir / (batches ? "on.json" : "off.json");
    const testing::CommandRun r =
        Hrad(solve + out.string() + (batches ? " --batch-grain 1000" : " --batches off"));
    ASSERT_EQ(r.status, 0) << r.output;
    (batches ? on : off) = ReadJson(out);
  }
  EXPECT_EQ(on["config"]["task_batches"], true);
  EXPECT_EQ(off["config"]["task_batches"], false);
  const int64_t transfers_on = on["stats"]["transfers"], transfers_off = off["stats"]["transfers"];
  // Without batches: a section to take each transfer and one to hand it back.
  EXPECT_GE(TaskManagerAcquisitions(off), 2 * transfers_off);
  EXPECT_EQ(on["config"]["task_batch_grain"], 1000);
  EXPECT_LT(TaskManagerAcquisitions(on), transfers_on / 4);
  const double shots_on = on["stats"]["shooting_iterations"],
               shots_off = off["stats"]["shooting_iterations"];
  EXPECT_NEAR(shots_on / shots_off, 1.0, 0.05);
  const double elements_on = on["stats"]["elements"], elements_off = off["stats"]["elements"];
  EXPECT_NEAR(elements_on / elements_off, 1.0, 0.02);
  EXPECT_NEAR(static_cast<double>(transfers_on) / static_cast<double>(transfers_off), 1.0, 0.05);
  // Nothing gained either way (energy: absorbed + unshot against emitted).
  for (const nlohmann::json* run : {&on, &off}) {
    const nlohmann::json& e = (*run)["energy"];
    for (int c = 0; c < 3; ++c) {
      const double emitted = e["emitted"][c], absorbed = e["absorbed"][c], unshot = e["unshot"][c];
      EXPECT_LE((absorbed + unshot - emitted) / emitted, 1e-4) << e.dump();
    }
  }
}

}  // namespace
}  // namespace hrad
