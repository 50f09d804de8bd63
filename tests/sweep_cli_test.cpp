// `hrad sweep` end to end: bad configs rejected with exit 2 and nothing written; a failing
// and a hanging child recorded while the sweep goes on; resume after a kill mid-write
// (nothing redone, half-written files ignored); a changed config refused without --force.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/hrad_command.h"
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using hrad::testing::CommandRun;
using hrad::testing::Hrad;
using hrad::testing::ReadJson;

fs::path Dir() {
  const fs::path d = fs::path(::testing::TempDir()) / "hrad_sweep_cli_test";
  fs::create_directories(d);
  return d;
}

std::string Write(const std::string& name, const std::string& text) {
  const fs::path p = Dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// run id -> started_at, for every run file.
std::map<std::string, std::string> Started(const fs::path& out) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    if (e.path().extension() == ".json")
      m[e.path().stem().string()] =
          ReadJson(e.path())["sweep"]["started_at"].get<std::string>() +
          std::to_string(fs::last_write_time(e.path()).time_since_epoch().count());
  return m;
}

void ExpectRejected(const std::string& name, const std::string& config,
                    const std::string& message) {
  const std::string path = Write(name, config);
  const fs::path out = Dir() / ("out-" + name);
  fs::remove_all(out);
  const CommandRun r = Hrad("sweep " + path + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(name), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for a bad config";
}

TEST(SweepCli, BadConfigsExit2WithTheJsonPath) {
  const std::string ok = R"("scenes": ["cornell"], "variants": ["sequential"])";
  ExpectRejected("threads.json", "{" + ok + R"(, "matrix": {"threads": [1, 2, 0]}})",
                 ": /matrix/threads/2: expected a positive integer");
  ExpectRejected("key.json", "{" + ok + R"(, "repetitons": 3})", ": /repetitons: unknown key");
  ExpectRejected("scene.json", R"({"scenes": ["cornell", "kitchen"], "variants": ["sequential"]})",
                 ": /scenes/1: unknown scene 'kitchen'");
  ExpectRejected("variant.json", R"({"scenes": ["cornell"], "variants": ["sequental"]})",
                 ": /variants/0: unknown value 'sequental'");
  ExpectRejected("solve.json", "{" + ok + R"(, "solve": {"convergence": 1.5}})",
                 ": /solve/convergence: expected a number in [0, 1)");
  ExpectRejected("syntax.json", "{" + ok + ",}", "not valid JSON");
  // Found by the sweep_config fuzzer: a number past a double's range was an internal error.
  ExpectRejected("overflow.json", "{" + ok + R"(, "repetitions": 1e999})",
                 "a number too large for a double");
  const CommandRun missing =
      Hrad("sweep " + (Dir() / "none.json").string() + " --out " + (Dir() / "out-none").string());
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_FALSE(fs::exists(Dir() / "out-none"));
}

// A quick Cornell solve twice, a child that exits 2 (a bad option through extra_args)
// twice, and one that would run for hours, killed at its 1.5 s limit.
const char* kFailing = R"({
  "scenes": ["cornell"], "solve": {"epsilon": 0.05, "convergence": 0.9},
  "variants": ["sequential"], "repetitions": 2,
  "matrix": [
    {},
    {"variants": ["transfer"], "threads": 2},
    {"extra_args": ["--max-elements", "0"]},
    {"scenes": ["office-floor"], "solve": {"order": 3, "epsilon": 1e-9, "convergence": 0.9999},
     "repetitions": 1, "time_limit_seconds": 1.5}
  ]})";

// Each test sweeps into its own directory: CTest runs them as parallel processes.
class SweepRun : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    config_ = Write(name + ".json", kFailing);
    out_ = Dir() / ("out-" + name);
    fs::remove_all(out_);
    const auto t0 = std::chrono::steady_clock::now();
    first_ = Hrad("sweep " + config_ + " --out " + out_.string());
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::string config_;
  fs::path out_;
  CommandRun first_;
  double seconds_ = 0;
};

TEST_F(SweepRun, FailuresAreRecordedAndTheSweepGoesOn) {
  ASSERT_EQ(first_.status, 0) << first_.output;
  EXPECT_LT(seconds_, 30) << "the hanging child was not stopped at its limit";
  const json summary = ReadJson(out_ / "summary.json");
  EXPECT_EQ(summary["runs"]["planned"], 7);
  EXPECT_EQ(summary["runs"]["ok"], 4);
  EXPECT_EQ(summary["runs"]["failed"], 3);
  int exit2 = 0, timeouts = 0;
  for (const auto& e : fs::directory_iterator(out_ / "runs")) {
    const json run = ReadJson(e.path());
    const json& s = run["sweep"];
    EXPECT_TRUE(s.contains("load")) << e.path();
    if (s["status"] == "ok") {
      EXPECT_TRUE(run.contains("surfaces")) << e.path();
      EXPECT_GE(run["stats"]["convergence"].get<double>(), 0.9);
      continue;
    }
    if (s["reason"] == "exit status 2") {
      ++exit2;
      EXPECT_NE(s["stderr_tail"].get<std::string>().find("max-elements"), std::string::npos)
          << s.dump();
    }
    if (s["timed_out"].get<bool>()) {
      ++timeouts;
      EXPECT_EQ(s["reason"].get<std::string>().rfind("timeout after", 0), 0u) << s.dump();
      EXPECT_LT(s["process_wall_seconds"].get<double>(), 5);
    }
  }
  EXPECT_EQ(exit2, 2);
  EXPECT_EQ(timeouts, 1);
  // The parallel configuration has its speed-up against the sequential one.
  bool found = false;
  for (const json& c : summary["configurations"])
    if (c["variant"] == "transfer") {
      found = true;
      EXPECT_GT(c["speedup_vs_sequential"].get<double>(), 0);
      EXPECT_TRUE(c["answer_deviation"].contains("power_weighted_mean")) << c.dump();
    }
  EXPECT_TRUE(found);
  EXPECT_TRUE(fs::is_empty(out_ / "tmp"));
}

TEST_F(SweepRun, ResumeKeepsFinishedRunsAndIgnoresHalfWrittenFiles) {
  ASSERT_EQ(first_.status, 0) << first_.output;
  const auto before = Started(out_);
  ASSERT_EQ(before.size(), 7u);
  // A sweep killed mid-write leaves a temp file beside the runs and its child's scratch.
  std::ofstream(out_ / "runs" / "cornell.sequential.t1.0000.r0.json.hrad-tmp-4242")
      << "{\"sweep\": {\"st";
  std::ofstream(out_ / "tmp" / "x.json.hrad-tmp-4243") << "{";
  // And one finished run removed: only it is run again.
  std::string removed;
  for (const auto& [id, unused] : before)
    if (id.find(".transfer.") != std::string::npos && id.size() > 3 &&
        id.substr(id.size() - 3) == ".r1")
      removed = id;
  ASSERT_FALSE(removed.empty());
  fs::remove(out_ / "runs" / (removed + ".json"));

  const CommandRun again = Hrad("sweep " + config_ + " --out " + out_.string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("removed half-written"), std::string::npos) << again.output;
  const auto after = Started(out_);
  ASSERT_EQ(after.size(), 7u);
  for (const auto& [id, when] : before)
    if (id != removed) {
      EXPECT_EQ(after.at(id), when) << id << " was redone";
    }
  EXPECT_FALSE(fs::exists(out_ / "runs" / "cornell.sequential.t1.0000.r0.json.hrad-tmp-4242"));
  EXPECT_TRUE(fs::is_empty(out_ / "tmp"));
  EXPECT_EQ(ReadJson(out_ / "summary.json")["runs"]["ok"], 4);
  EXPECT_EQ(ReadJson(out_ / "summary.json")["this_invocation"]["ran"], 1);
}

TEST_F(SweepRun, RetryFailedRedoesOnlyTheFailed) {
  ASSERT_EQ(first_.status, 0) << first_.output;
  const auto before = Started(out_);
  const CommandRun r = Hrad("sweep " + config_ + " --out " + out_.string() + " --retry-failed -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;  // -q
  const auto after = Started(out_);
  int redone = 0;
  for (const auto& [id, when] : before) {
    const bool failed = ReadJson(out_ / "runs" / (id + ".json"))["sweep"]["status"] == "failed";
    if (after.at(id) != when) {
      ++redone;
      EXPECT_TRUE(failed) << id;
    }
  }
  EXPECT_EQ(redone, 3);
}

// --status and --merge read a local sweep too (Slurm's own part: tests/slurm/): every run
// done or failed with its reason; the merge writes the summary the sweep wrote.
TEST_F(SweepRun, StatusAndMergeOfALocalSweep) {
  ASSERT_EQ(first_.status, 0) << first_.output;
  const json written = ReadJson(out_ / "summary.json");
  const CommandRun status = Hrad("sweep " + config_ + " --out " + out_.string() + " --status");
  ASSERT_EQ(status.status, 0) << status.output;
  EXPECT_NE(status.output.find("7 runs: 4 done 3 failed (0 Slurm arrays)"), std::string::npos)
      << status.output;
  EXPECT_NE(status.output.find("exit status 2"), std::string::npos) << status.output;
  EXPECT_NE(status.output.find("timeout after"), std::string::npos) << status.output;
  fs::remove(out_ / "summary.json");
  const CommandRun merge = Hrad("sweep " + config_ + " --out " + out_.string() + " --merge");
  ASSERT_EQ(merge.status, 0) << merge.output;
  json merged = ReadJson(out_ / "summary.json");
  json before = written;
  before.erase("this_invocation");
  EXPECT_EQ(merged, before);
  // Slurm options without --slurm, a line break in one, a sweep directory an #SBATCH line
  // cannot name: usage errors, before anything is written or submitted.
  EXPECT_EQ(Hrad("sweep " + config_ + " --out " + out_.string() + " --partition x").status, 2);
  const CommandRun newline = Hrad("sweep " + config_ + " --out " + out_.string() +
                                  " --slurm --account \"$(printf 'a\\nb')\"");
  EXPECT_EQ(newline.status, 2) << newline.output;
  const CommandRun blank =
      Hrad("sweep " + config_ + " --out '" + (Dir() / "a b").string() + "' --slurm");
  EXPECT_EQ(blank.status, 2) << blank.output;
  EXPECT_NE(blank.output.find("#SBATCH --output"), std::string::npos) << blank.output;
  EXPECT_FALSE(fs::exists(Dir() / "a b"));
  // Two modes at once, or a directory without a sweep: usage errors.
  EXPECT_EQ(Hrad("sweep " + config_ + " --out " + out_.string() + " --status --merge").status, 2);
  EXPECT_EQ(Hrad("sweep " + config_ + " --out " + (Dir() / "no-sweep-here").string() +
                 " --status")
                .status,
            2);
}

TEST_F(SweepRun, ChangedConfigRefusedUnlessForced) {
  ASSERT_EQ(first_.status, 0) << first_.output;
  const std::string changed = Write("changed-config.json", R"({"scenes": ["cornell"],
      "solve": {"epsilon": 0.05, "convergence": 0.9}, "variants": ["sequential"], "repetitions": 3})");
  const CommandRun refused = Hrad("sweep " + changed + " --out " + out_.string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  const CommandRun dry = Hrad("sweep " + changed + " --out " + out_.string() + " --dry-run");
  EXPECT_EQ(dry.status, 0) << dry.output;
  EXPECT_NE(dry.output.find("1 configurations, 3 runs, 1 to run"), std::string::npos) << dry.output;
  const std::string hash = ReadJson(out_ / "plan.json")["config_hash"];
  const CommandRun forced = Hrad("sweep " + changed + " --out " + out_.string() + " --force -q");
  EXPECT_EQ(forced.status, 0) << forced.output;
  EXPECT_EQ(ReadJson(out_ / "summary.json")["this_invocation"]["ran"], 1);  // r0, r1 kept
  EXPECT_NE(ReadJson(out_ / "plan.json")["config_hash"], hash);
}

}  // namespace

TEST(SweepCli, InterruptKillsTheChildAndRecordsNothing) {
  const std::string config = Write("hang.json", R"({"scenes": ["office-floor"],
      "solve": {"order": 3, "epsilon": 1e-9}, "variants": ["transfer"], "threads": 2})");
  const fs::path out = Dir() / "out-hang";
  fs::remove_all(out);
  const std::string sh =
      "sh -c '" + std::string(HRAD_BINARY) + " sweep " + config + " --out " + out.string() +
      " -q & p=$!; sleep 1.5; kill -TERM $p; wait $p; echo rc=$?; " +
      "sleep 0.3; pgrep -f [o]ut-hang/tmp || echo no-child'";  // [o]: not sh itself
  FILE* pipe = popen(sh.c_str(), "r");
  std::string output;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
  pclose(pipe);
  EXPECT_NE(output.find("rc=130"), std::string::npos) << output;
  EXPECT_NE(output.find("no-child"), std::string::npos) << output;
  EXPECT_TRUE(fs::is_empty(out / "runs"));
  EXPECT_TRUE(fs::is_empty(out / "tmp"));
}
