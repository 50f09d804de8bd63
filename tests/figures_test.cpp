// analysis/figures.py on a hand-made sweep directory: every figure in PNG and SVG, simulated
// entries accepted, and a summary without data skips figures instead of failing. Skipped
// when /usr/bin/python3 has no matplotlib.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

int Run(const std::string& cmd, std::string* output) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) output->append(buf, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool HaveMatplotlib() {
  std::string out;
  return Run("/usr/bin/python3 -c 'import matplotlib, numpy'", &out) == 0;
}

std::string Figures(const fs::path& dir, std::string* output) {
  return std::to_string(
      Run("/usr/bin/python3 " HRAD_SOURCE_DIR "/analysis/figures.py " + dir.string(), output));
}

json Config(const std::string& variant, int threads, const std::string& queue, double wall,
            bool simulated_cache) {
  json c = {
      {"scene", "office-floor"},
      {"variant", variant},
      {"threads", threads},
      {"queue", queue},
      {"lazy_copy", "on"},
      {"lures", "on"},
      {"arena", "thread"},
      {"scheduler", "paper"},
      {"pin", "none"},
      {"wall_seconds", {{"median", wall}}},
      {"speedup_vs_sequential", 2.0 / wall},
      {"speedup_note", nullptr},
      {"cumulated_seconds",
       {{"complete", threads * wall},
        {"lock", 0.1 * threads},
        {"corrected", threads * wall - 0.1 * threads}}},
      {"idle_task_seconds", 0.05},
      {"idle_barrier_seconds", 0.01},
      {"shots", 60},
      {"locks",
       {{"receiver", {{"wait_seconds", 0.06}}}, {"task_manager", {{"wait_seconds", 0.04}}}}},
      {"memory", {{"utilisation", 0.2 + 0.1 * threads}}},
      {"answer_deviation", {{"power_weighted_mean", 0.001}, {"worst_at_1_percent_power", 0.004}}}};
  c["cache"] = simulated_cache
                   ? json{{"simulated", true}, {"d1_hit_rate", 0.97}, {"ll_hit_rate", 0.5}}
                   : json{{"available", false}, {"reason", "no counters"}};
  return c;
}

TEST(Figures, EveryFigureInPngAndSvg) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_figures_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "simulated");
  json configs = json::array({Config("sequential", 1, "optimized", 2.0, true)});
  for (const std::string variant : {"emitter", "transfer"})
    for (const std::string queue : {"naive", "optimized"})
      for (int t : {1, 2}) configs.push_back(Config(variant, t, queue, 2.2 / t, false));
  std::ofstream(dir / "summary.json") << json{{"configurations", configs}}.dump();
  std::ofstream(dir / "simulated" / "transfer.json") << json{
      {"configurations",
       {{{"variant", "transfer"},
         {"queue", "optimized"},
         {"threads", 4},
         {"speedup_vs_sequential", 3.5},
         {"simulated", true}},
        {{"variant", "transfer"},
         {"queue", "optimized"},
         {"threads", 8},
         {"speedup_vs_sequential", 6.0},
         {"simulated", true}}}}}.dump();
  std::string output;
  ASSERT_EQ(Figures(dir, &output), "0") << output;
  for (const char* name : {"fig5_1a", "fig5_1b", "locks", "schedulers", "arena", "cache"})
    for (const char* ext : {".png", ".svg"}) {
      const fs::path p = dir / "figures" / (std::string(name) + ext);
      EXPECT_TRUE(fs::exists(p)) << p << "\n" << output;
      if (fs::exists(p)) {
        EXPECT_GT(fs::file_size(p), 1000u) << p;
      }
    }
}

// analysis/simulation.py on the committed validation (results/simulation/debian-vm-2cpu):
// the table has every case, and the three simulated figures come in PNG and SVG.
TEST(Figures, SimulationTableAndFiguresFromTheCommittedResults) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_figures_test_simulation";
  fs::remove_all(dir);
  std::string output;
  std::string cmd = "/usr/bin/python3 " HRAD_SOURCE_DIR "/analysis/simulation.py";
  cmd += " " HRAD_SOURCE_DIR "/results/simulation/debian-vm-2cpu";
  cmd += " --out " + (dir / "figures").string();
  cmd += " --table " + dir.string();
  ASSERT_EQ(::Run(cmd, &output), 0) << output;
  for (const char* name : {"fig5_1a", "fig5_1b", "locks"})
    for (const char* ext : {".png", ".svg"}) {
      const fs::path p = dir / "figures" / (std::string(name) + ext);
      EXPECT_TRUE(fs::exists(p) && fs::file_size(p) > 1000u) << p << "\n" << output;
    }
  std::ifstream in(dir / "validation.json");
  const json rows = json::parse(in);
  ASSERT_EQ(rows.size(), 12u);  // 2 scenes x 3 variants x 2 lists
  for (const json& r : rows) EXPECT_NEAR(r["error_1"].get<double>(), 0.0, 0.001) << r.dump();
}

TEST(Figures, MissingDataSkipsFiguresWithAMessage) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_figures_test_empty";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json")
      << json{{"configurations", {Config("sequential", 1, "optimized", 2.0, false)}}}.dump();
  std::string output;
  ASSERT_EQ(Figures(dir, &output), "0") << output;
  EXPECT_NE(output.find("skipped fig5_1a"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(dir / "figures" / "fig5_1a.png"));
  std::string bad;
  EXPECT_NE(Figures(dir / "nowhere", &bad), "0");
}


// analysis/history.py on a hand-made history: the figure in PNG and SVG, a broken line
// refused with its line number.
TEST(Figures, HistoryOverCommits) {
  if (!HaveMatplotlib()) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib";
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_figures_test_history";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream h(dir / "regression.jsonl");
    for (int i = 0; i < 3; ++i)
      h << json{{"commit", "c" + std::to_string(i)},
                {"commit_date", "2026-12-2" + std::to_string(i)},
                {"machine", "m"},
                {"cases",
                 {{"seq", {{"instructions", 1e9 * (1 + 0.1 * i)}, {"elements", 100}, {"normalized_time", 2.0}}},
                  {"par-2", {{"normalized_time", 1.1}, {"speedup", 1.8}}},
                  {"broken", {{"error", "exit status 2"}}}}}}
                  .dump()
        << "\n";
  }
  std::string output;
  const std::string cmd = "/usr/bin/python3 " HRAD_SOURCE_DIR "/analysis/history.py ";
  ASSERT_EQ(::Run(cmd + (dir / "regression.jsonl").string() + " --out " + (dir / "fig").string(), &output), 0)
      << output;
  EXPECT_GT(fs::file_size(dir / "fig" / "history.png"), 10000u);
  EXPECT_GT(fs::file_size(dir / "fig" / "history.svg"), 10000u);
  std::ofstream(dir / "regression.jsonl", std::ios::app) << "{not json\n";
  std::string bad;
  EXPECT_NE(::Run(cmd + (dir / "regression.jsonl").string() + " --out " + (dir / "fig").string(), &bad), 0);
  EXPECT_NE(bad.find("regression.jsonl:4: not a JSON line"), std::string::npos) << bad;
}

}  // namespace
