// The regression check's rules on hand-made measurements with known verdicts: counters
// exact (energy to its tolerance), the instruction and miss thresholds, the time ratio,
// parallel invariants, missing and new cases, a failed run, repetitions that disagree, and
// baselines from another machine class or toolchain. And the cases file's validation.
#include "bench/regression_compare.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench/regression_cases.h"
#include "bench/regression_measure.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Sequential(double instructions = 1e9, int elements = 100, double time = 10) {
  return {{"kind", "sequential"},
          {"counters",
           {{"elements", elements},
            {"links", 5000},
            {"energy_emitted", {1.0, 1.0, 1.0}},
            {"energy_absorbed", {0.5, 0.5, 0.5}}}},
          {"nondeterministic", json::array()},
          {"normalized_time", time},
          {"instructions",
           {{"instructions", instructions}, {"d1_misses", 1e6}, {"ll_data_misses", 1e4}}}};
}

json Parallel(double speedup = 1.8, double answer = 0.001) {
  return {{"kind", "parallel"},
          {"against", "seq"},
          {"counters", {{"elements", 100}, {"transfers", 70}, {"shooting_iterations", 9}}},
          {"invariants",
           {{"energy_created", 1e-5}, {"answer_deviation", answer}, {"elements_share", 0}}},
          {"normalized_time", 6.0},
          {"speedup", speedup}};
}

json Measurement(json cases, const std::string& machine = "AMD EPYC, 2 PUs",
                 const std::string& compiler = "gcc 12") {
  return {{"date", "2026-12-21T00:00:00Z"},
          {"machine", {{"class", machine}}},
          {"toolchain", {{"compiler", compiler}, {"valgrind", "valgrind-3.19.0"}}},
          {"calibration", {{"median", 0.04}}},
          {"cases", std::move(cases)}};
}

const RegressionRow* Find(const RegressionReport& r, const std::string& c,
                          const std::string& signal) {
  for (const RegressionRow& row : r.rows)
    if (row.case_name == c && row.signal == signal) return &row;
  return nullptr;
}

Verdict VerdictOf(const RegressionReport& r, const std::string& c, const std::string& signal) {
  const RegressionRow* row = Find(r, c, signal);
  EXPECT_NE(row, nullptr) << c << " / " << signal;
  return row ? row->verdict : Verdict::kOk;
}

TEST(RegressionRules, UnchangedPasses) {
  const json m = Measurement({{"seq", Sequential()}, {"par", Parallel()}});
  const RegressionReport r = CompareRegression(m, m, RegressionRules{});
  EXPECT_EQ(r.Failures(), 0);
  EXPECT_EQ(VerdictOf(r, "seq", "counters"), Verdict::kOk);
  EXPECT_EQ(VerdictOf(r, "seq", "instructions"), Verdict::kOk);
  EXPECT_EQ(VerdictOf(r, "par", "speed-up"), Verdict::kOk);
  EXPECT_TRUE(r.same_machine && r.same_toolchain);
}

TEST(RegressionRules, InstructionsFailOnlyBeyondTheThreshold) {
  const json base = Measurement({{"seq", Sequential(1e9)}});
  RegressionRules rules;
  rules.instruction_threshold = 0.02;
  EXPECT_EQ(VerdictOf(CompareRegression(base, Measurement({{"seq", Sequential(1.019e9)}}), rules),
                      "seq", "instructions"),
            Verdict::kOk);
  const RegressionReport slower =
      CompareRegression(base, Measurement({{"seq", Sequential(1.021e9)}}), rules);
  EXPECT_EQ(VerdictOf(slower, "seq", "instructions"), Verdict::kFail);
  EXPECT_EQ(slower.FailedCases(), std::vector<std::string>{"seq"});
  // Fewer instructions pass, with a note to keep the gain.
  const RegressionReport faster =
      CompareRegression(base, Measurement({{"seq", Sequential(0.9e9)}}), rules);
  EXPECT_EQ(VerdictOf(faster, "seq", "instructions"), Verdict::kOk);
  EXPECT_NE(Find(faster, "seq", "instructions")->note.find("rewrite"), std::string::npos);
}

TEST(RegressionRules, MissesHaveTheirOwnThreshold) {
  json now = Sequential();
  now["instructions"]["d1_misses"] = 1.05e6;  // +5 %: under the 10 % miss threshold
  EXPECT_EQ(VerdictOf(CompareRegression(Measurement({{"seq", Sequential()}}),
                                        Measurement({{"seq", now}}), RegressionRules{}),
                      "seq", "d1_misses (simulated)"),
            Verdict::kOk);
  now["instructions"]["ll_data_misses"] = 1.2e4;  // +20 %
  EXPECT_EQ(VerdictOf(CompareRegression(Measurement({{"seq", Sequential()}}),
                                        Measurement({{"seq", now}}), RegressionRules{}),
                      "seq", "ll_data_misses (simulated)"),
            Verdict::kFail);
}

TEST(RegressionRules, AnyCounterChangeFailsWithBothValues) {
  const RegressionReport r =
      CompareRegression(Measurement({{"seq", Sequential(1e9, 100)}}),
                        Measurement({{"seq", Sequential(1e9, 101)}}), RegressionRules{});
  ASSERT_EQ(r.Failures(), 1);
  const RegressionRow* row = Find(r, "seq", "elements");
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->baseline, "100");
  EXPECT_EQ(row->now, "101");
  EXPECT_EQ(row->change, "+1.00 %");
  EXPECT_EQ(Find(r, "seq", "counters"), nullptr);  // no "all equal" row
}

TEST(RegressionRules, EnergyIsEqualToItsTolerance) {
  json now = Sequential();
  now["counters"]["energy_absorbed"] = {0.5 + 2e-10, 0.5, 0.5};  // under 1e-9 x 3 W emitted
  EXPECT_EQ(CompareRegression(Measurement({{"seq", Sequential()}}), Measurement({{"seq", now}}),
                              RegressionRules{})
                .Failures(),
            0);
  now["counters"]["energy_absorbed"] = {0.5 + 1e-8, 0.5, 0.5};
  EXPECT_EQ(VerdictOf(CompareRegression(Measurement({{"seq", Sequential()}}),
                                        Measurement({{"seq", now}}), RegressionRules{}),
                      "seq", "energy_absorbed"),
            Verdict::kFail);
}

TEST(RegressionRules, TimeFailsOnlyBeyondTheRatio) {
  const json base = Measurement({{"seq", Sequential(1e9, 100, 10)}, {"par", Parallel(1.8)}});
  EXPECT_EQ(CompareRegression(
                base, Measurement({{"seq", Sequential(1e9, 100, 14.9)}, {"par", Parallel(1.21)}}),
                RegressionRules{})
                .Failures(),
            0);
  const RegressionReport r = CompareRegression(
      base, Measurement({{"seq", Sequential(1e9, 100, 15.1)}, {"par", Parallel(1.19)}}),
      RegressionRules{});
  EXPECT_EQ(VerdictOf(r, "seq", "normalised time"), Verdict::kFail);
  EXPECT_EQ(VerdictOf(r, "par", "speed-up"), Verdict::kFail);
}

TEST(RegressionRules, AnotherMachineClassComparesCountersAndReportsTimes) {
  const json base = Measurement({{"seq", Sequential(1e9, 100, 10)}}, "Intel Xeon, 64 PUs");
  const RegressionReport r =
      CompareRegression(base, Measurement({{"seq", Sequential(2e9, 101, 30)}}), RegressionRules{});
  EXPECT_FALSE(r.same_machine);
  EXPECT_EQ(VerdictOf(r, "seq", "elements"), Verdict::kFail);
  EXPECT_EQ(VerdictOf(r, "seq", "instructions"), Verdict::kReported);
  EXPECT_EQ(VerdictOf(r, "seq", "normalised time"), Verdict::kReported);
  EXPECT_EQ(r.Failures(), 1);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("Intel Xeon"), std::string::npos);
}

TEST(RegressionRules, AnotherToolchainReportsInstructionsAndComparesTimes) {
  const json base = Measurement({{"seq", Sequential(1e9, 100, 10)}}, "AMD EPYC, 2 PUs", "gcc 13");
  const RegressionReport r =
      CompareRegression(base, Measurement({{"seq", Sequential(2e9, 100, 20)}}), RegressionRules{});
  EXPECT_TRUE(r.same_machine);
  EXPECT_FALSE(r.same_toolchain);
  EXPECT_EQ(VerdictOf(r, "seq", "instructions"), Verdict::kReported);
  EXPECT_EQ(VerdictOf(r, "seq", "normalised time"), Verdict::kFail);
}

TEST(RegressionRules, MissingCasesFailNewCasesAreReported) {
  const json base = Measurement({{"seq", Sequential()}, {"gone", Sequential()}});
  const RegressionReport r = CompareRegression(
      base, Measurement({{"seq", Sequential()}, {"fresh", Sequential()}}), RegressionRules{});
  EXPECT_EQ(VerdictOf(r, "gone", "run"), Verdict::kFail);
  EXPECT_EQ(VerdictOf(r, "fresh", "counters"), Verdict::kNew);
  EXPECT_EQ(VerdictOf(r, "fresh", "instructions"), Verdict::kNew);
  EXPECT_EQ(r.FailedCases(), std::vector<std::string>{"gone"});
}

TEST(RegressionRules, FailedRunsAndDisagreeingRepetitionsFail) {
  json broken = {{"kind", "sequential"}, {"error", "hrad solve: exit status 2: no such scene"}};
  json flaky = Sequential();
  flaky["nondeterministic"] = {"elements"};
  const RegressionReport r =
      CompareRegression(Measurement({{"a", Sequential()}, {"b", Sequential()}}),
                        Measurement({{"a", broken}, {"b", flaky}}), RegressionRules{});
  EXPECT_EQ(VerdictOf(r, "a", "run"), Verdict::kFail);
  EXPECT_NE(Find(r, "a", "run")->note.find("no such scene"), std::string::npos);
  EXPECT_EQ(VerdictOf(r, "b", "determinism"), Verdict::kFail);
}

TEST(RegressionRules, ParallelInvariantsAreCheckedCountersOnlyReported) {
  json off = Parallel(1.8, 0.05);  // 5 % off the sequential answer
  off["counters"]["elements"] = 180;
  const RegressionReport r = CompareRegression(Measurement({{"par", Parallel()}}),
                                               Measurement({{"par", off}}), RegressionRules{});
  EXPECT_EQ(VerdictOf(r, "par", "answer vs sequential"), Verdict::kFail);
  EXPECT_EQ(VerdictOf(r, "par", "energy created vs sequential"), Verdict::kOk);
  EXPECT_EQ(VerdictOf(r, "par", "elements"), Verdict::kReported);
  EXPECT_EQ(r.Failures(), 1);
}

// The element invariant: off the sequential count, or off the range its order seeds span.
TEST(RegressionRules, ElementsAreHeldToTheSequentialCountOrItsReorderings) {
  EXPECT_DOUBLE_EQ(ElementsOffShare(784, 784, {}), 0);
  EXPECT_NEAR(ElementsOffShare(776, 784, {}), 8.0 / 784, 1e-15);
  EXPECT_NEAR(ElementsOffShare(800, 784, {}), 16.0 / 784, 1e-15);
  EXPECT_DOUBLE_EQ(ElementsOffShare(780, 784, {780, 784, 784}), 0);
  EXPECT_NEAR(ElementsOffShare(776, 784, {780, 784, 784}), 4.0 / 784, 1e-15);
  EXPECT_NEAR(ElementsOffShare(792, 784, {780, 788}), 4.0 / 784, 1e-15);
  EXPECT_DOUBLE_EQ(ElementsOffShare(10, 0, {}), 0);  // nothing to compare with
}

TEST(RegressionRules, MarkdownHasTheTableAndTheOutcome) {
  const json base = Measurement({{"seq", Sequential(1e9)}});
  const RegressionReport r =
      CompareRegression(base, Measurement({{"seq", Sequential(1.5e9)}}), RegressionRules{});
  const std::string md = RegressionMarkdown(r, base, Measurement({{"seq", Sequential(1.5e9)}}));
  EXPECT_NE(md.find("| case | signal | baseline | now | change | verdict |"), std::string::npos);
  EXPECT_NE(md.find("| seq | instructions | 1,000,000,000 | 1,500,000,000 | +50.00 % | **FAIL**"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("**failed**: 1 of"), std::string::npos);
}

// --- The cases file -------------------------------------------------------------------

std::string CasesError(const std::string& text) {
  try {
    ParseRegressionCases(text, "cases.json", ::testing::TempDir());
  } catch (const RegressionCasesError& e) {
    return e.what();
  }
  return "";
}

TEST(RegressionCasesFile, ParsesCasesAndRules) {
  const RegressionCases c = ParseRegressionCases(
      R"({"repetitions": 2, "rules": {"instruction_threshold": 0.01},
          "cases": [{"name": "a", "scene": "cornell", "args": ["--order", "1"]},
                    {"name": "b", "scene": "cornell", "args": ["--order", "1"], "variant": "transfer",
                     "threads": 2, "against": "a"},
                    {"name": "m", "micro": "fixed/link"},
                    {"name": "s", "scene": "cornell", "order_seeds": [1, 5]}]})",
      "cases.json", ::testing::TempDir());
  ASSERT_EQ(c.cases.size(), 4u);
  EXPECT_TRUE(c.cases[0].order_seeds.empty());
  EXPECT_EQ(c.cases[3].order_seeds, (std::vector<int>{1, 5}));
  EXPECT_EQ(c.repetitions, 2);
  EXPECT_DOUBLE_EQ(c.rules.instruction_threshold, 0.01);
  EXPECT_DOUBLE_EQ(c.rules.time_ratio, 1.5);
  EXPECT_EQ(c.cases[0].kind, CaseKind::kSequential);
  EXPECT_EQ(c.cases[1].kind, CaseKind::kParallel);
  EXPECT_EQ(c.cases[2].kind, CaseKind::kMicro);
}

TEST(RegressionCasesFile, BadInputIsLocated) {
  EXPECT_EQ(
      CasesError("{\"cases\": [\n  {\"name\": \"a\", \"scene\": \"cornell\", \"colour\": 1}]}"),
      "cases.json:2:47: /cases/0/colour: unknown key (case keys: against, args, cachegrind, micro, "
      "name, order_seeds, scene, threads, variant, what)");
  EXPECT_NE(CasesError(R"({"cases": [{"name": "a", "scene": "cornell"},
                          {"name": "b", "scene": "cornell", "variant": "emitter", "threads": 2,
                           "against": "a", "order_seeds": [1]}]})")
                .find("only a sequential case has order seeds"),
            std::string::npos);
  EXPECT_NE(CasesError(R"({"cases": [{"name": "a", "scene": "cornell", "order_seeds": [0]}]})")
                .find("/cases/0/order_seeds/0: expected an integer in [1,"),
            std::string::npos);
  EXPECT_NE(CasesError(R"({"cases": [{"name": "a", "scene": "cornell", "order_seeds": 3}]})")
                .find("expected a list of integers"),
            std::string::npos);
  EXPECT_NE(CasesError(R"({"cases": [{"name": "a", "scene": "cornell",
                          "args": ["--order-seed", "2"], "order_seeds": [1]}]})")
                .find("already set --order-seed"),
            std::string::npos);
  EXPECT_NE(CasesError(R"({"cases": [{"name": "m", "micro": "x", "order_seeds": [1]}]})")
                .find("not a key of a micro case"),
            std::string::npos);
  EXPECT_NE(
      CasesError(R"({"cases": [{"name": "a", "scene": "no-such-scene"}]})").find("unknown scene"),
      std::string::npos);
  EXPECT_NE(
      CasesError(R"({"cases": [{"name": "a", "scene": "cornell", "args": ["--threads", "2"]}]})")
          .find("the check sets --threads itself"),
      std::string::npos);
  EXPECT_NE(CasesError(
                R"({"cases": [{"name": "b", "scene": "cornell", "variant": "transfer", "threads": 2,
                          "against": "a"}]})")
                .find("no sequential case 'a' before this one"),
            std::string::npos);
  EXPECT_NE(CasesError(R"({"cases": [{"name": "a", "scene": "cornell"},
                          {"name": "b", "scene": "cornell", "args": ["--order", "3"], "variant": "emitter",
                           "threads": 2, "against": "a"}]})")
                .find("another scene or with other args"),
            std::string::npos);
  EXPECT_NE(
      CasesError(R"({"cases": [{"name": "a", "scene": "cornell"}, {"name": "a", "micro": "x"}]})")
          .find("name given twice"),
      std::string::npos);
  EXPECT_NE(CasesError(R"({"rules": {"time_ratio": 0.9}, "cases": [{"name": "a", "micro": "x"}]})")
                .find("a ratio above 1"),
            std::string::npos);
  EXPECT_EQ(CasesError("{\"cases\": [\n}"), "cases.json:2:1: not valid JSON");
}

}  // namespace
}  // namespace hrad
