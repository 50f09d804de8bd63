// End-to-end tests of the `hrad` command: exit statuses, no partial output on bad input,
// result JSON contents, byte-identical surfaces for the same input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/hrad_command.h"

namespace {

namespace fs = std::filesystem;

using hrad::testing::CommandRun;
using hrad::testing::Hrad;

fs::path Dir() {
  const fs::path d = fs::path(::testing::TempDir()) / "hrad_cli_test";
  fs::create_directories(d);
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kPlates = R"({"name": "two-plates",
 "materials": {"lamp": {"reflectance": [0, 0, 0], "emission": [1, 1, 1]},
               "grey": {"reflectance": [0.5, 0.5, 0.5]}},
 "surfaces": [
  {"name": "emitter", "material": "lamp", "vertices": [[0, 0, 1], [0, 1, 1], [1, 1, 1], [1, 0, 1]]},
  {"name": "receiver", "material": "grey", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]}],
 "point_lights": [{"name": "bulb", "position": [0.5, 0.5, 2], "power": [10, 10, 10]}]})";

TEST(Cli, SolveWritesResultPictureAndMesh) {
  const std::string scene = Write("plates.json", kPlates);
  const fs::path json = Dir() / "r.json", png = Dir() / "r.png", ply = Dir() / "r.ply";
  const CommandRun r = Hrad("solve " + scene + " --json " + json.string() + " --png " + png.string() +
                     " --ply " + ply.string() + " --width 64 --height 48 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(Read(json));
  EXPECT_EQ(j["scene"]["name"], "two-plates");
  EXPECT_EQ(j["scene"]["surfaces"], 2);
  EXPECT_EQ(j["scene"]["emitters"], 1);
  EXPECT_EQ(j["scene"]["point_lights"], 1);
  EXPECT_EQ(j["config"]["variant"], "sequential");
  EXPECT_EQ(j["config"]["order"], 2);
  EXPECT_EQ(j["config"]["order_seed"], 0);
  EXPECT_GE(j["stats"]["convergence"].get<double>(), 0.999);
  EXPECT_TRUE(j["effects"]["direct_light"].get<bool>());
  // The bulb is above the emitter plate, which shadows the receiver from it completely.
  EXPECT_TRUE(j["effects"]["visibility"].get<bool>());
  ASSERT_EQ(j["surfaces"].size(), 2u);
  EXPECT_EQ(j["surfaces"][1]["name"], "receiver");
  EXPECT_NEAR(j["surfaces"][1]["radiosity"][0].get<double>(), 0.0999, 2e-4);
  EXPECT_TRUE(j["papi"].contains("available"));
  EXPECT_TRUE(j["topology"].contains("cores"));
  EXPECT_EQ(Read(png).substr(1, 3), "PNG");
  EXPECT_EQ(Read(ply).substr(0, 4), "ply\n");
}

// A refinement too fine for the memory it may use stops refining, says why on stderr and in
// the JSON (complete: false), and still converges and writes its results: exit status 0.
TEST(Cli, AMemoryBudgetStopsRefinementCleanly) {
  const fs::path json = Dir() / "budget.json";
  const CommandRun r =
      Hrad("solve cornell --epsilon 1e-5 --max-memory 0.0001 --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("memory budget reached"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(Read(json));
  EXPECT_FALSE(j["complete"].get<bool>());
  EXPECT_EQ(j["incomplete_because"][0], "memory budget reached: refinement stopped early");
  EXPECT_TRUE(j["stats"]["element_budget_reached"].get<bool>());
  // 0.0001 GiB at 352 bytes a second-order element (twice its stride).
  EXPECT_EQ(j["config"]["max_elements"], 107374 / 352);
  EXPECT_LE(j["stats"]["elements"].get<int64_t>(), j["config"]["max_elements"].get<int64_t>());
  EXPECT_GE(j["stats"]["convergence"].get<double>(), 0.999);
  // Without a budget in the way: complete.
  ASSERT_EQ(Hrad("solve cornell -q --json " + json.string()).status, 0);
  EXPECT_TRUE(nlohmann::json::parse(Read(json))["complete"].get<bool>());
  EXPECT_EQ(Hrad("solve cornell --max-memory -1").status, 2);
}

TEST(Cli, OrderSeedIsRecorded) {
  const fs::path json = Dir() / "seeded.json";
  const CommandRun r = Hrad("solve cornell -q --epsilon 1e-2 --order-seed 5 --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(Read(json))["config"]["order_seed"], 5);
}

// Seed 0 is the default draw; another seed casts other rays (another answer in shadow).
TEST(Cli, VisibilitySeedIsRecordedAndDrawsOtherRays) {
  const fs::path base = Dir() / "vseed_default.json", zero = Dir() / "vseed0.json",
                 three = Dir() / "vseed3.json";
  const std::string solve = "solve occluded-plates:occluder=strip -q --order 3 --json ";
  ASSERT_EQ(Hrad(solve + base.string()).status, 0);
  ASSERT_EQ(Hrad(solve + zero.string() + " --visibility-seed 0").status, 0);
  ASSERT_EQ(Hrad(solve + three.string() + " --visibility-seed 3").status, 0);
  const nlohmann::json b = nlohmann::json::parse(Read(base)), z = nlohmann::json::parse(Read(zero)),
                       t = nlohmann::json::parse(Read(three));
  EXPECT_EQ(t["config"]["visibility_seed"], 3);
  EXPECT_EQ(z["surfaces"], b["surfaces"]);
  EXPECT_EQ(z["stats"]["visibility_rays"], b["stats"]["visibility_rays"]);
  EXPECT_NE(t["surfaces"], b["surfaces"]);
  const CommandRun negative = Hrad("solve cornell --visibility-seed -2");
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.output.find("visibility-seed must be"), std::string::npos) << negative.output;
}

TEST(Cli, OrderBatchIsRecordedAndChecked) {
  const fs::path json = Dir() / "batched.json";
  const CommandRun r = Hrad("solve cornell -q --epsilon 1e-2 --order-batch 4 --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(Read(json))["config"]["order_batch"], 4);
  const CommandRun zero = Hrad("solve cornell --order-batch 0");
  EXPECT_EQ(zero.status, 2);
  EXPECT_NE(zero.output.find("order-batch must be at least 1"), std::string::npos) << zero.output;
  const CommandRun parallel = Hrad("solve cornell --variant emitter --threads 2 --order-batch 2");
  EXPECT_EQ(parallel.status, 2);
  EXPECT_NE(parallel.output.find("schedules its own"), std::string::npos) << parallel.output;
  EXPECT_EQ(Hrad("solve cornell --order-batch 2 --order-seed 1").status, 2);
}

TEST(Cli, VisibilityDrawsAreRecordedAndChecked) {
  const fs::path json = Dir() / "fresh.json";
  const CommandRun r =
      Hrad("solve cornell -q --epsilon 1e-2 --visibility-draws fresh --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(Read(json))["config"]["visibility_draws"], "fresh");
  const fs::path bad = Dir() / "warm.json";
  const CommandRun w = Hrad("solve cornell --visibility-draws warm --json " + bad.string());
  EXPECT_EQ(w.status, 2);
  EXPECT_NE(w.output.find("--visibility-draws must be frozen or fresh"), std::string::npos)
      << w.output;
  EXPECT_FALSE(fs::exists(bad));
  const fs::path acc = Dir() / "accuracy-warm";
  EXPECT_EQ(Hrad("accuracy cornell --visibility-draws warm --out " + acc.string()).status, 2);
  EXPECT_FALSE(fs::exists(acc));
}

TEST(Cli, SameInputGivesByteIdenticalSurfaces) {
  const fs::path a = Dir() / "a.json", b = Dir() / "b.json";
  ASSERT_EQ(Hrad("solve cornell -q --json " + a.string()).status, 0);
  ASSERT_EQ(Hrad("solve cornell -q --json " + b.string()).status, 0);
  const auto ja = nlohmann::json::parse(Read(a)), jb = nlohmann::json::parse(Read(b));
  EXPECT_EQ(ja["surfaces"].dump(), jb["surfaces"].dump());
}

// Every kind of bad input: exit status 2, a message naming the file, the item and the
// problem, and no output file.
struct BadInput {
  const char* name;
  std::string scene;
  std::string expect;  // in the message
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithAMessageAndNoOutput) {
  const std::string path = Write(std::string(GetParam().name) + ".json", GetParam().scene);
  const fs::path out = Dir() / (std::string(GetParam().name) + "-out.json");
  fs::remove(out);
  const CommandRun r = Hrad("solve " + path + " -q --json " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(GetParam().expect), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::string(GetParam().name) + ".json:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // No temporary of this output left behind either (others' may exist: CTest runs the
  // cases as parallel processes in one folder).
  for (const auto& f : fs::directory_iterator(Dir()))
    EXPECT_NE(f.path().string().rfind(out.string() + ".hrad-tmp", 0), 0u) << f.path();
}

std::string WithSurface(const std::string& surface, const std::string& materials =
                            R"("grey": {"reflectance": [0.5, 0.5, 0.5]})") {
  return R"({"materials": {)" + materials + R"(}, "surfaces": [)" + surface + "]}";
}

INSTANTIATE_TEST_SUITE_P(
    All, CliBadInput,
    ::testing::Values(
        BadInput{"unknown-key", R"({"surfaces": [], "colour": 1})", "unknown key 'colour'"},
        BadInput{"unknown-material",
                 WithSurface(R"({"name": "w", "material": "gold", "vertices": [[0,0,0],[1,0,0],[1,1,0]]})"),
                 "gold"},
        BadInput{"non-planar",
                 WithSurface(R"({"name": "bent", "material": "grey", "vertices": [[0,0,0],[1,0,0],[1,1,0.2],[0,1,0]]})"),
                 "bent"},
        BadInput{"zero-area",
                 WithSurface(R"({"name": "flat", "material": "grey", "vertices": [[0,0,0],[1,0,0],[2,0,0]]})"),
                 "flat"},
        BadInput{"infinite",
                 WithSurface(R"({"name": "far", "material": "grey", "vertices": [[0,0,0],[1e999,0,0],[1,1,0]]})"),
                 "far"},
        BadInput{"reflectance",
                 WithSurface(R"({"name": "w", "material": "grey", "vertices": [[0,0,0],[1,0,0],[1,1,0]]})",
                             R"("grey": {"reflectance": [1.2, 0.5, 0.5]})"),
                 "reflectance"},
        BadInput{"emission",
                 WithSurface(R"({"name": "w", "material": "grey", "vertices": [[0,0,0],[1,0,0],[1,1,0]]})",
                             R"("grey": {"reflectance": [0.5, 0.5, 0.5], "emission": [-1, 0, 0]})"),
                 "emission"},
        BadInput{"power",
                 R"({"materials": {"g": {"reflectance": [0.5,0.5,0.5]}}, "surfaces": [{"name": "w", "material": "g", "vertices": [[0,0,0],[1,0,0],[1,1,0]]}], "point_lights": [{"name": "bulb", "position": [0,0,1], "power": [-1,1,1]}]})",
                 "bulb"},
        BadInput{"duplicate",
                 WithSurface(R"({"name": "w", "material": "grey", "vertices": [[0,0,0],[1,0,0],[1,1,0]]},
                                {"name": "w", "material": "grey", "vertices": [[0,0,1],[1,0,1],[1,1,1]]})"),
                 "'w'"},
        BadInput{"syntax", R"({"surfaces": [)", "syntax"}),
    [](const auto& param_info) {
      std::string n = param_info.param.name;
      for (char& c : n)
        if (c == '-') c = '_';
      return n;
    });

TEST(Cli, BadUsageExitsTwo) {
  EXPECT_EQ(Hrad("solve").status, 2);
  EXPECT_EQ(Hrad("solve cornell --order 4").status, 2);
  EXPECT_EQ(Hrad("solve cornell --epsilon -1").status, 2);
  EXPECT_EQ(Hrad("solve cornell --convergence 1").status, 2);
  EXPECT_EQ(Hrad("solve cornell --oracle magic").status, 2);
  EXPECT_EQ(Hrad("solve cornell --camera 1,2").status, 2);
  EXPECT_EQ(Hrad("solve no-such-scene").status, 2);
  EXPECT_EQ(Hrad("solve furnace:reflectance=1").status, 2);
  EXPECT_EQ(Hrad("solve furnace:colour=3").status, 2);
  EXPECT_EQ(Hrad("solve furnace:tiles=0").status, 2);
  EXPECT_EQ(Hrad("frobnicate").status, 2);
  const CommandRun detail = Hrad("solve cornell --receiver-detail 1.5");
  EXPECT_EQ(detail.status, 2);
  EXPECT_NE(detail.output.find("receiver-detail must be"), std::string::npos) << detail.output;
  const CommandRun siblings = Hrad("solve cornell --sibling-share 101");
  EXPECT_EQ(siblings.status, 2);
  EXPECT_NE(siblings.output.find("sibling-share must be"), std::string::npos) << siblings.output;
  const CommandRun negative = Hrad("solve cornell --order-seed -1");
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.output.find("order-seed must be"), std::string::npos) << negative.output;
  const CommandRun seeded = Hrad("solve cornell --variant transfer --threads 2 --order-seed 1");
  EXPECT_EQ(seeded.status, 2);
  EXPECT_NE(seeded.output.find("--order-seed"), std::string::npos) << seeded.output;
  const fs::path out = Dir() / "nodir" / "x" / "r.json";
  const CommandRun r = Hrad("solve parallel-plates --json " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
}

TEST(Cli, ScenesListsTheBuiltins) {
  const CommandRun r = Hrad("scenes");
  ASSERT_EQ(r.status, 0);
  for (const char* name : {"cornell", "furnace", "parallel-plates", "perpendicular-plates",
                           "office-floor", "office-building", "office-room"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
  EXPECT_EQ(Hrad("--help").status, 0);
}

}  // namespace

namespace {

// A solve's peak memory is its own: started from a large process (a sweep that has read a
// 100 MB run JSON), it does not report the parent's size at fork as its peak.
TEST(Cli, PeakMemoryIsTheSolvesOwnNotItsParents) {
  const fs::path dir = fs::temp_directory_path() / ("hrad_cli_peak_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<char> ballast(400u << 20);
  for (size_t i = 0; i < ballast.size(); i += 4096) ballast[i] = 1;  // resident, not just reserved
  const std::string json = (dir / "c.json").string();
  const pid_t child = fork();  // as the sweep starts its runs (popen's vfork would not copy)
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl(HRAD_BINARY, HRAD_BINARY, "solve", "cornell", "-q", "--json", json.c_str(), nullptr);
    _exit(127);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const double peak = hrad::testing::ReadJson(dir / "c.json")["memory"]["peak_rss_bytes"];
  EXPECT_GT(peak, 1e6);
  EXPECT_LT(peak, 300e6) << "the parent's 400 MB counted as the solve's own";
  EXPECT_EQ(ballast[4096], 1);
  fs::remove_all(dir);
}

}  // namespace
