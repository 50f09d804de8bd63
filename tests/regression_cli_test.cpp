// `hrad regress` end to end on a small set (a Cornell solve, its 2-thread transfer run): a
// baseline written and then passed; a deliberate ~10 % slowdown of the transfer kernel
// (HRAD_TEST_EXTRA_KERNEL_WORK, which only this test sets) fails the instruction check and
// names the case while every counter stays equal; a doctored baseline (one counter changed)
// fails the counter check; bad input exits 2 and writes no baseline. CTest runs other tests
// beside this one, so its times are judged by a ratio of 100: here only the deterministic
// signals are under test. At convergence 0.9 the shooting order alone moves a 2-thread run's
// answer up to about 1 % from sequential's (seen: 0.78 %, 1.04 %), so its answer rule is 5 %.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/hrad_command.h"

namespace {

namespace fs = std::filesystem;
using hrad::testing::CommandRun;
using hrad::testing::Hrad;
using nlohmann::json;

class RegressCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // CTest runs each test in its own process, two at a time: each writes its own baseline.
    dir_ = fs::path(::testing::TempDir()) / ("hrad_regression_cli_test." + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // parallel_energy 1e-2: on this small open Cornell solve (ε 1e-2) sixteen sequential
    // shooting orders alone leave −28.04 % to −28.91 % of the emitted power unaccounted for
    // (it escapes), so a 2-thread run's order "creates" up to 0.26 % against the paper
    // order with no fault (it did 0.11 % under load in one full test run: the default 1e-3
    // made this test flaky). The real set's office-room stays at 1e-3 (worst 2.3e-4).
    std::ofstream(dir_ / "cases.json") << R"({
      "repetitions": 2,
      "rules": {"time_ratio": 100, "parallel_answer": 0.05, "parallel_energy": 0.01},
      "cases": [
        {"name": "cornell-small", "scene": "cornell",
         "args": ["--order", "1", "--epsilon", "1e-2", "--convergence", "0.9"],
         "order_seeds": [1, 2]},
        {"name": "cornell-transfer-2", "scene": "cornell",
         "args": ["--order", "1", "--epsilon", "1e-2", "--convergence", "0.9"],
         "variant": "transfer", "threads": 2, "against": "cornell-small"}
      ]})";
    baseline_run_ = Hrad("regress " + Cases() + " --out " + Out("write") + " --write-baseline " +
                         Baseline() + " --reason 'the test writes its own'");
  }

  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string Cases() { return (dir_ / "cases.json").string(); }
  static std::string Baseline() { return (dir_ / "baseline" / "regression.json").string(); }
  static std::string Out(const std::string& name) { return (dir_ / name).string(); }
  static json Read(const std::string& path) {
    std::ifstream in(path);
    return json::parse(in);
  }

  static fs::path dir_;
  static CommandRun baseline_run_;
};

fs::path RegressCommand::dir_;
CommandRun RegressCommand::baseline_run_;

TEST_F(RegressCommand, WritesABaselineWithItsReason) {
  ASSERT_EQ(baseline_run_.status, 0) << baseline_run_.output;
  const json b = Read(Baseline());
  EXPECT_EQ(b["reason"], "the test writes its own");
  const json& c = b["cases"]["cornell-small"];
  EXPECT_GT(c["counters"]["elements"].get<int>(), 0);
  EXPECT_GT(c["instructions"]["instructions"].get<double>(), 1e7);
  EXPECT_GT(c["normalized_time"].get<double>(), 0);
  EXPECT_GT(b["cases"]["cornell-transfer-2"]["speedup"].get<double>(), 0);
  // The order seeds' solves, whose element counts widen the parallel case's element rule.
  const json& seeds = c["order_seed_elements"];
  EXPECT_EQ(seeds["seeds"], json::array({1, 2}));
  ASSERT_EQ(seeds["elements"].size(), 2u);
  for (const json& e : seeds["elements"]) EXPECT_GT(e.get<double>(), 0);
}

TEST_F(RegressCommand, UnchangedCodePasses) {
  ASSERT_EQ(baseline_run_.status, 0) << baseline_run_.output;
  const CommandRun r =
      Hrad("regress " + Cases() + " --out " + Out("same") + " --baseline " + Baseline());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("| cornell-small | counters |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("**passed**"), std::string::npos);
  EXPECT_TRUE(fs::exists(Out("same") + "/report.md"));
}

TEST_F(RegressCommand, ASlowerTransferKernelFailsTheInstructionCheck) {
  ASSERT_EQ(baseline_run_.status, 0) << baseline_run_.output;
  const CommandRun r = Hrad("regress " + Cases() + " --out " + Out("slow") + " --baseline " +
                                Baseline() + " --only cornell-small",
                            "HRAD_TEST_EXTRA_KERNEL_WORK=4");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("FAILED: 1 signals in cornell-small"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| cornell-small | counters |"), std::string::npos)
      << "counters must stay equal";
  const json m = Read(Out("slow") + "/regression.json");
  const json b = Read(Baseline());
  const double change =
      m["cases"]["cornell-small"]["instructions"]["instructions"].get<double>() /
          b["cases"]["cornell-small"]["instructions"]["instructions"].get<double>() -
      1;
  EXPECT_GT(change, 0.05);  // the extra work is about 10 % of the solve
  EXPECT_LT(change, 0.20);
}

TEST_F(RegressCommand, ADoctoredBaselineFailsTheCounterCheck) {
  ASSERT_EQ(baseline_run_.status, 0) << baseline_run_.output;
  json b = Read(Baseline());
  b["cases"]["cornell-small"]["counters"]["links"] =
      b["cases"]["cornell-small"]["counters"]["links"].get<int>() + 1;
  const std::string doctored = (dir_ / "doctored.json").string();
  std::ofstream(doctored) << b.dump();
  const CommandRun r = Hrad("regress " + Cases() + " --out " + Out("doctored") + " --baseline " +
                            doctored + " --only cornell-small --no-instructions");
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_NE(r.output.find("| cornell-small | links |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("work counter changed"), std::string::npos);
}

TEST_F(RegressCommand, BadInputExitsTwoAndWritesNoBaseline) {
  const std::string nowhere = (dir_ / "never" / "regression.json").string();
  CommandRun r =
      Hrad("regress " + Cases() + " --out " + Out("bad") + " --write-baseline " + nowhere);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--write-baseline needs --reason"), std::string::npos) << r.output;
  r = Hrad("regress " + Cases() + " --out " + Out("bad"));
  EXPECT_EQ(r.status, 2);
  r = Hrad("regress " + Cases() + " --out " + Out("bad") + " --baseline " + Cases());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("not a regression baseline"), std::string::npos) << r.output;
  r = Hrad("regress " + Cases() + " --out " + Out("bad") + " --baseline " + Baseline() +
           " --only nosuch");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("no case 'nosuch'"), std::string::npos) << r.output;
  const std::string broken = (dir_ / "broken.json").string();
  std::ofstream(broken)
      << "{\"cases\": [{\"name\": \"x\", \"scene\": \"cornell\", \"threads\": 0}]}";
  r = Hrad("regress " + broken + " --out " + Out("bad") + " --write-baseline " + nowhere +
           " --reason x");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("broken.json:1:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(nowhere));
}

}  // namespace
