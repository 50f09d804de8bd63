// Summary arithmetic on a hand-made runs directory with known answers: medians, spread,
// speed-ups, efficiency, cumulated complete/lock/corrected times, idle time, the element
// difference note, arena utilisation and the answer's deviation from sequential.
#include "bench/sweep_summary.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench/answer_deviation.h"
#include "bench/sweep_config.h"
#include "bench/sweep_store.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A `hrad solve` result as the sweep records it. Locks: two classes waiting `lock` s in all
// at 1 GHz; each of the threads idles 0.1 s for tasks.
json MakeRun(const std::string& id, double wall, int threads, int elements, double lock,
             double red_a = 1.0) {
  json locks = json::array({{{"class", "receiver"},
                             {"acquisitions", 10},
                             {"contended", 2},
                             {"wait_cycles", lock * 0.25e9},
                             {"hold_cycles", 0}},
                            {{"class", "task_manager"},
                             {"acquisitions", 4},
                             {"contended", 1},
                             {"wait_cycles", lock * 0.75e9},
                             {"hold_cycles", 0}}});
  json workers = json::array();
  for (int i = 0; i < threads; ++i)
    workers.push_back({{"worker", i},
                       {"busy_cycles", 1e9},
                       {"idle_task_cycles", 1e8},
                       {"idle_barrier_cycles", 5e7}});
  return {
      {"scene", {{"name", "cornell"}}},
      {"stats",
       {{"wall_seconds", wall},
        {"elements", elements},
        {"shooting_iterations", 7},
        {"visibility_rays", 100},
        {"leaves", elements / 2},
        {"convergence", 0.99}}},
      {"surfaces", json::array({{{"name", "a"}, {"area", 1.0}, {"radiosity", {red_a, 1.0, 1.0}}},
                                {{"name", "b"}, {"area", 1.0}, {"radiosity", {2.0, 2.0, 2.0}}}})},
      {"locks", locks},
      {"threads", workers},
      {"cycles_per_second", 1e9},
      {"memory", {{"element_bytes_in_use", 50}, {"element_bytes_reserved", 200}}},
      {"papi", {{"available", false}, {"reason", "no counters in this VM"}}},
      {"sweep",
       {{"id", id},
        {"status", "ok"},
        {"process_wall_seconds", wall + 0.05},
        {"load", {{"under_load", wall == 1.2}}}}}};
}

void Put(const fs::path& dir, const std::string& id, const json& j) {
  std::ofstream(dir / "runs" / (id + ".json")) << j.dump();
}

class SweepSummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: CTest runs them as parallel processes.
    dir_ = fs::path(::testing::TempDir()) /
           ("hrad_sweep_summary_test." +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "runs");
    config_ = ParseSweepConfig(R"({"scenes": ["cornell"], "variants": ["sequential", "transfer"],
                                   "threads": [1, 2], "repetitions": 3})",
                               "c.json", ".", 2);
    plan_ = ExpandPlan(config_);
    ASSERT_EQ(plan_.settings.size(), 3u);  // sequential, transfer x1, transfer x2
    auto id = [&](int setting, int rep) {
      return plan_.settings[setting].id + ".r" + std::to_string(rep);
    };
    const double seq[] = {1.0, 1.2, 0.9}, one[] = {1.1, 1.3, 1.2};
    for (int r = 0; r < 3; ++r) {
      Put(dir_, id(0, r), MakeRun(id(0, r), seq[r], 1, 1000, 0));
      Put(dir_, id(1, r), MakeRun(id(1, r), one[r], 1, 1005, 0.01));
    }
    // Two threads: one run is 10 % off on one channel, one is exact, the third failed.
    Put(dir_, id(2, 0), MakeRun(id(2, 0), 0.6, 2, 1030, 0.1, 1.1));
    Put(dir_, id(2, 1), MakeRun(id(2, 1), 0.5, 2, 1030, 0.2));
    Put(dir_, id(2, 2),
        {{"sweep", {{"id", id(2, 2)}, {"status", "failed"}, {"reason", "timeout after 2 s"}}}});
    // Half-written files never count.
    std::ofstream(dir_ / "runs" / (id(0, 0) + ".json.hrad-tmp-77")) << "{\"stats\": {";
    summary_ = SummarizeSweep(plan_, ReadRuns(dir_.string()));
  }
  const json& Config(int setting) { return summary_["configurations"][setting]; }

  fs::path dir_;
  SweepConfig config_;
  SweepPlan plan_;
  json summary_;
};

TEST_F(SweepSummaryTest, CountsRuns) {
  EXPECT_EQ(summary_["runs"]["planned"], 9);
  EXPECT_EQ(summary_["runs"]["ok"], 8);
  EXPECT_EQ(summary_["runs"]["failed"], 1);
  EXPECT_EQ(summary_["runs"]["under_load"], 2);  // the two 1.2 s runs
  EXPECT_EQ(Config(2)["runs"]["failures"][0]["reason"], "timeout after 2 s");
}

TEST_F(SweepSummaryTest, MediansAndSpread) {
  EXPECT_DOUBLE_EQ(Config(0)["wall_seconds"]["median"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(Config(0)["wall_seconds"]["min"].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(Config(0)["wall_seconds"]["max"].get<double>(), 1.2);
  EXPECT_NEAR(Config(0)["wall_seconds"]["spread"].get<double>(), 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(Config(1)["wall_seconds"]["median"].get<double>(), 1.2);
  EXPECT_DOUBLE_EQ(Config(2)["wall_seconds"]["median"].get<double>(), 0.55);  // even count
  EXPECT_NEAR(Config(2)["wall_seconds"]["spread"].get<double>(), 0.1 / 0.55, 1e-12);
  EXPECT_NEAR(Config(2)["process_seconds_median"].get<double>(), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({4, 1, 2, 3}), 2.5);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST_F(SweepSummaryTest, SpeedUpsAndEfficiency) {
  EXPECT_EQ(SequentialReference(plan_, 2), 0);
  EXPECT_EQ(OneThreadReference(plan_, 2), 1);
  EXPECT_EQ(Config(2)["sequential_reference"], plan_.settings[0].id);
  EXPECT_NEAR(Config(2)["speedup_vs_sequential"].get<double>(), 1.0 / 0.55, 1e-12);
  EXPECT_NEAR(Config(2)["speedup_vs_one_thread"].get<double>(), 1.2 / 0.55, 1e-12);
  EXPECT_NEAR(Config(2)["efficiency"].get<double>(), 1.0 / 0.55 / 2, 1e-12);
  EXPECT_NEAR(Config(1)["speedup_vs_sequential"].get<double>(), 1.0 / 1.2, 1e-12);
  EXPECT_DOUBLE_EQ(Config(0)["speedup_vs_sequential"].get<double>(), 1.0);
}

TEST_F(SweepSummaryTest, CumulatedTimesAndIdle) {
  const json& c = Config(2)["cumulated_seconds"];
  EXPECT_NEAR(c["complete"].get<double>(), 2 * 0.55, 1e-12);
  EXPECT_NEAR(c["lock"].get<double>(), 0.15, 1e-12);  // median of 0.1 and 0.2
  EXPECT_NEAR(c["corrected"].get<double>(), 1.1 - 0.15, 1e-12);
  EXPECT_NEAR(Config(2)["locks"]["task_manager"]["wait_seconds"].get<double>(), 0.75 * 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(Config(2)["locks"]["receiver"]["acquisitions"].get<double>(), 10);
  EXPECT_NEAR(Config(2)["idle_task_seconds"].get<double>(), 0.2, 1e-12);  // 2 workers x 0.1 s
  EXPECT_NEAR(Config(2)["idle_barrier_seconds"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(Config(0)["cumulated_seconds"]["corrected"].get<double>(), 1.0, 1e-12);
}

TEST_F(SweepSummaryTest, ElementsNoteCountsMemoryAndCache) {
  EXPECT_NEAR(Config(2)["elements_vs_sequential"].get<double>(), 0.03, 1e-12);
  EXPECT_TRUE(Config(2)["speedup_note"].is_string());
  EXPECT_NE(Config(2)["speedup_note"].get<std::string>().find("+3.0 %"), std::string::npos);
  EXPECT_TRUE(Config(1)["speedup_note"].is_null());  // 0.5 % is within 1 %
  EXPECT_DOUBLE_EQ(Config(2)["shots"].get<double>(), 7);
  EXPECT_DOUBLE_EQ(Config(2)["rays"].get<double>(), 100);
  EXPECT_DOUBLE_EQ(Config(2)["memory"]["utilisation"].get<double>(), 0.25);
  EXPECT_FALSE(Config(2)["cache"]["available"].get<bool>());
  EXPECT_NE(Config(2)["cache"]["reason"].get<std::string>().find("no counters"), std::string::npos);
}

TEST_F(SweepSummaryTest, AnswerDeviationAsCompareSurfaces) {
  // Red: a is 1.1 against 1 (10 %); power-weighted: 1 * 0.1 / (1 + 2) in red.
  const json& d = Config(2)["answer_deviation"];
  EXPECT_NEAR(d["worst"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(d["power_weighted_mean"].get<double>(), 0.1 / 3, 1e-12);
  EXPECT_EQ(d["beyond_1_percent"], 1);
  EXPECT_EQ(d["channels"], 6);
  EXPECT_EQ(d["runs_compared"], 2);
  EXPECT_DOUBLE_EQ(Config(0)["answer_deviation"]["worst"].get<double>(), 0);
  std::string why;
  EXPECT_FALSE(
      CompareAnswers(MakeRun("x", 1, 1, 1, 0), json{{"scene", {{"name", "cornell"}}}}, &why));
  EXPECT_EQ(why, "no per-surface results");
}

TEST_F(SweepSummaryTest, CachegrindRatesAreLabelledSimulated) {
  const std::string id = plan_.settings[0].id + ".cachegrind";
  SweepPlan plan = plan_;
  plan.runs.push_back({id, 0, 0, true});
  json run = MakeRun(id, 30, 1, 1000, 0);
  run["cachegrind"] = {{"simulated", true}, {"d1_hit_rate", 0.97}, {"ll_hit_rate", 0.6}};
  Put(dir_, id, run);
  const json s = SummarizeSweep(plan, ReadRuns(dir_.string()));
  const json& cache = s["configurations"][0]["cache"];
  EXPECT_TRUE(cache["simulated"].get<bool>());
  EXPECT_DOUBLE_EQ(cache["d1_hit_rate"].get<double>(), 0.97);
  // The cachegrind run's 30 s do not count among the timed runs.
  EXPECT_DOUBLE_EQ(s["configurations"][0]["wall_seconds"]["median"].get<double>(), 1.0);
}

// A cluster's sweep: the same configurations on two kinds of node. Their runs are never
// pooled: one entry per machine, speed-ups against the sequential runs of the same machine.
TEST(SweepSummaryMachines, RunsFromDifferentMachinesAreNeverPooled) {
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_sweep_summary_machines";
  fs::remove_all(dir);
  fs::create_directories(dir / "runs");
  const SweepConfig config = ParseSweepConfig(
      R"({"scenes": ["cornell"], "variants": ["sequential", "transfer"], "threads": [2],
          "repetitions": 4})",
      "c.json", ".", 2);
  const SweepPlan plan = ExpandPlan(config);
  ASSERT_EQ(plan.settings.size(), 2u);  // sequential, transfer x2
  // Repetitions 0 and 1 ran on the fast kind (sequential 1 s, transfer 0.5 s), 2 and 3 on the
  // slow one (4 s and 3 s): pooled, the medians would be 2.5 s and 1.75 s.
  const double wall[2][4] = {{1.0, 1.0, 4.0, 4.0}, {0.5, 0.5, 3.0, 3.0}};
  for (int s = 0; s < 2; ++s)
    for (int r = 0; r < 4; ++r) {
      const std::string id = plan.settings[s].id + ".r" + std::to_string(r);
      json run = MakeRun(id, wall[s][r], s == 0 ? 1 : 2, 1000, 0);
      run["sweep"]["machine"] = r < 2 ? "fast kind" : "slow kind";
      Put(dir, id, run);
    }
  const json summary = SummarizeSweep(plan, ReadRuns(dir.string()));
  EXPECT_EQ(summary["machines"], json::array({"fast kind", "slow kind"}));
  EXPECT_EQ(summary["runs"]["ok"], 8);
  ASSERT_EQ(summary["configurations"].size(), 4u);
  std::map<std::string, json> by;  // "variant on machine"
  for (const json& c : summary["configurations"])
    by[c["variant"].get<std::string>() + " on " + c["machine"].get<std::string>()] = c;
  EXPECT_DOUBLE_EQ(by["transfer on fast kind"]["wall_seconds"]["median"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(by["transfer on slow kind"]["wall_seconds"]["median"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(by["transfer on fast kind"]["speedup_vs_sequential"].get<double>(), 2.0);
  EXPECT_NEAR(by["transfer on slow kind"]["speedup_vs_sequential"].get<double>(), 4.0 / 3.0,
              1e-12);
  EXPECT_EQ(by["sequential on slow kind"]["runs"]["ok"], 2);
  ASSERT_FALSE(summary["notes"].empty());
  EXPECT_NE(summary["notes"].back().get<std::string>().find("2 kinds of machine"),
            std::string::npos);
}

}  // namespace
}  // namespace hrad
