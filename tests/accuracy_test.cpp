// `hrad accuracy`: the error measures on hand-made values with known answers, and the
// command end to end (exact and converged references, the cache, bad arguments).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/hrad_command.h"

#include "bench/accuracy_error.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;

TEST(CompareSurfaces, KnownAnswers) {
  // Areas 1 and 3; reference 2 and 1; solution 2.2 and 0.9.
  const std::vector<SurfaceValue> ref = {{"a", 1, 2, 0.01}, {"b", 3, 1, 0.0}};
  const std::vector<SurfaceValue> sol = {{"b", 3, 0.9, 0}, {"a", 1, 2.2, 0}, {"c", 5, 7, 0}};
  const AccuracyError e = CompareSurfaces(sol, ref);
  // L1: (1*0.2 + 3*0.1) / (1*2 + 3*1) = 0.5 / 5.
  EXPECT_NEAR(e.l1, 0.1, 1e-12);
  // L2: sqrt((1*0.04 + 3*0.01) / (1*4 + 3*1)) = sqrt(0.07 / 7).
  EXPECT_NEAR(e.l2, 0.1, 1e-12);
  // Worst: a is 10 % off, b 10 % off: either; both are 0.1.
  EXPECT_NEAR(e.worst, 0.1, 1e-12);
  EXPECT_NEAR(e.reference_error, 0.01 / 5, 1e-15);
}

TEST(CompareSurfaces, WorstIgnoresSurfacesCarryingNothing) {
  const std::vector<SurfaceValue> ref = {{"big", 1, 1, 0}, {"speck", 1e-9, 1, 0}};
  const std::vector<SurfaceValue> sol = {{"big", 1, 1.01, 0}, {"speck", 1e-9, 3, 0}};
  const AccuracyError e = CompareSurfaces(sol, ref);
  EXPECT_EQ(e.worst_surface, "big");
  EXPECT_NEAR(e.worst, 0.01, 1e-12);
}

TEST(CompareSurfaces, MissingSurfaceIsAnError) {
  EXPECT_THROW(CompareSurfaces({{"a", 1, 1, 0}}, {{"b", 1, 1, 0}}), std::invalid_argument);
}

TEST(PointwiseL1, KnownAnswer) {
  PointSamples ref, sol;
  ref.radiosity = {1, 3};
  ref.weight = {1, 1};
  sol.radiosity = {2, 2};  // the averages agree; the points are off by 1 each
  sol.weight = {1, 1};
  EXPECT_NEAR(PointwiseL1(sol, ref), 0.5, 1e-12);
  sol.radiosity.push_back(0);
  sol.weight.push_back(1);
  EXPECT_THROW(PointwiseL1(sol, ref), std::invalid_argument);
}

using hrad::testing::CommandRun;
using hrad::testing::Hrad;
using hrad::testing::ReadJson;

fs::path FreshDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("hrad_accuracy_test_" + name);
  fs::remove_all(d);
  return d;
}

TEST(AccuracyCommand, ExactSceneErrorFallsWithEpsilon) {
  const fs::path dir = FreshDir("exact");
  const CommandRun r = Hrad("accuracy occluded-plates:occluder=offset --orders 2 --epsilons "
                            "1e-2,1e-4 --repetitions 1 -q --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = ReadJson(dir / "accuracy.json");
  EXPECT_EQ(j["reference"]["kind"], "exact");
  ASSERT_EQ(j["points"].size(), 2u);
  const nlohmann::json& coarse = j["points"][0];
  const nlohmann::json& fine = j["points"][1];
  EXPECT_EQ(coarse["epsilon"], 1e-2);
  EXPECT_GT(coarse["elements"].get<int64_t>(), 0);
  EXPECT_GT(fine["elements"].get<int64_t>(), coarse["elements"].get<int64_t>());
  EXPECT_LT(fine["error"]["l1"].get<double>(), 1e-2);
  EXPECT_LE(fine["error"]["l1"].get<double>(), coarse["error"]["l1"].get<double>() + 1e-4);
  EXPECT_GT(fine["wall_seconds"].get<double>(), 0);
  EXPECT_FALSE(fs::exists(dir / "reference.json"));  // exact answers need no reference solve
}

// Other draws of the rays give other errors; seed 0's is the point's, the one reported
// without seeds.
TEST(AccuracyCommand, VisibilitySeedsGiveTheErrorsSpread) {
  const fs::path one = FreshDir("seed0"), four = FreshDir("seeds4") / "made" / "with parents";
  const std::string args = "accuracy occluded-plates:occluder=strip --orders 3 --epsilons 1e-3 "
                           "--repetitions 1 -q --out ";
  const CommandRun a = Hrad(args + one.string());
  const CommandRun b = Hrad(args + "'" + four.string() + "' --visibility-seeds 4");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  const nlohmann::json p = ReadJson(four / "accuracy.json")["points"][0];
  EXPECT_EQ(p["error"], ReadJson(one / "accuracy.json")["points"][0]["error"]);
  EXPECT_FALSE(ReadJson(one / "accuracy.json")["points"][0].contains("error_over_seeds"));
  const nlohmann::json& s = p["error_over_seeds"];
  EXPECT_EQ(s["seeds"], 4);
  const double l1 = p["error"]["l1"];
  EXPECT_LE(s["l1"]["min"].get<double>(), l1);
  EXPECT_GE(s["l1"]["max"].get<double>(), l1);
  EXPECT_GT(s["l1"]["max"].get<double>(), s["l1"]["min"].get<double>());  // the rays differ
  EXPECT_GT(s["l1"]["sd"].get<double>(), 0);
  EXPECT_LE(s["l1"]["mean"].get<double>(), s["l1"]["max"].get<double>());
  EXPECT_GE(s["l1"]["mean"].get<double>(), s["l1"]["min"].get<double>());
}

TEST(AccuracyCommand, ConvergedReferenceIsCachedAndReused) {
  const fs::path dir = FreshDir("reference");
  const std::string args = "accuracy cornell --orders 1,2 --epsilons 3e-2 --repetitions 1 "
                           "--reference-order 2 --reference-epsilon 1e-2 --convergence 0.99 "
                           "--out " + dir.string();
  const CommandRun first = Hrad(args);
  ASSERT_EQ(first.status, 0) << first.output;
  EXPECT_NE(first.output.find("reference solve"), std::string::npos) << first.output;
  const nlohmann::json j = ReadJson(dir / "accuracy.json");
  EXPECT_EQ(j["reference"]["kind"], "solution");
  EXPECT_EQ(j["reference"]["settings"]["order"], 2);
  ASSERT_EQ(j["points"].size(), 2u);
  for (const nlohmann::json& p : j["points"]) {
    const double l1 = p["error"]["l1"], pw = p["error"]["pointwise_l1"];
    EXPECT_TRUE(std::isfinite(l1) && l1 >= 0 && l1 < 0.2) << p.dump();
    // Errors that cancel in a surface's average still count pointwise.
    EXPECT_GE(pw, l1 * 0.999) << p.dump();
    EXPECT_LT(pw, 0.5) << p.dump();
  }
  const CommandRun second = Hrad(args);
  ASSERT_EQ(second.status, 0) << second.output;
  EXPECT_NE(second.output.find("reference from"), std::string::npos) << second.output;
  EXPECT_EQ(ReadJson(dir / "accuracy.json")["points"][0]["error"],
            j["points"][0]["error"]);

  // The figures of that directory (skipped where Debian's matplotlib is missing).
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null") != 0)
    GTEST_SKIP() << "no matplotlib for /usr/bin/python3";
  const std::string draw = "/usr/bin/python3 " HRAD_SOURCE_DIR "/analysis/accuracy.py " +
                           dir.string() + " 2>&1";
  ASSERT_EQ(std::system(draw.c_str()), 0) << draw;
  for (const char* name : {"accuracy_time", "accuracy_elements", "accuracy_time_pointwise",
                           "accuracy_elements_pointwise"})
    for (const char* ext : {".png", ".svg"})
      EXPECT_GT(fs::file_size(dir / "figures" / (std::string(name) + ext)), 1000u) << name << ext;
}

TEST(AccuracyCommand, BadArgumentsExit2AndWriteNothing) {
  const fs::path dir = FreshDir("bad");
  for (const std::string bad : {"--orders 4 --epsilons 1e-3", "--orders 1 --epsilons 0",
                                "--orders 1 --epsilons 1e-3 --repetitions 0",
                                "--orders 1 --epsilons 1e-3 --visibility-seeds 0"}) {
    const CommandRun r = Hrad("accuracy cornell " + bad + " -q --out " + dir.string());
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir / "accuracy.json")) << bad;
  }
  const CommandRun r = Hrad("accuracy no-such-scene --out " + dir.string());
  EXPECT_EQ(r.status, 2) << r.output;
}

}  // namespace
}  // namespace hrad
