// Sweep configs and plans: expansion, round-robin repetitions, stable ids, config errors
// naming the JSON path of the bad field.
#include "bench/sweep_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <thread>

#include "bench/sweep_config.h"
#include "bench/sweep_progress.h"

namespace hrad {
namespace {

SweepConfig Parse(const std::string& text, int nproc = 2) {
  return ParseSweepConfig(text, "config.json", ".", nproc);
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const SweepConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kMatrix = R"({
  "scenes": ["cornell", "furnace"],
  "variants": ["sequential", "transfer"],
  "threads": [1, 2],
  "queue": ["naive", "optimized"],
  "repetitions": 2
})";

TEST(SweepPlan, ExpandsEveryCombinationSequentialOnce) {
  const SweepPlan plan = ExpandPlan(Parse(kMatrix));
  // Per scene: sequential once (one thread, mechanisms ignored) + transfer x 2 threads x 2 queues.
  ASSERT_EQ(plan.settings.size(), 10u);
  int sequential = 0;
  for (const SweepSetting& s : plan.settings) {
    if (s.variant == "sequential") {
      ++sequential;
      EXPECT_EQ(s.threads, 1);
      EXPECT_EQ(s.queue, "optimized");
    }
  }
  EXPECT_EQ(sequential, 2);
  EXPECT_EQ(plan.runs.size(), 20u);
}

TEST(SweepPlan, RepetitionsInterleaveRoundRobin) {
  const SweepPlan plan = ExpandPlan(Parse(kMatrix));
  const size_t n = plan.settings.size();
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(plan.runs[i].repetition, int(i / n)) << plan.runs[i].id;
    EXPECT_EQ(plan.runs[i].setting, int(i % n)) << plan.runs[i].id;
    EXPECT_EQ(plan.runs[i].id, plan.settings[i % n].id + ".r" + std::to_string(i / n));
  }
}

TEST(SweepPlan, IdsAreStableReadableAndIdentifyTheComputation) {
  const SweepPlan a = ExpandPlan(Parse(kMatrix));
  const SweepPlan b = ExpandPlan(Parse(kMatrix));
  for (size_t i = 0; i < a.runs.size(); ++i) EXPECT_EQ(a.runs[i].id, b.runs[i].id);
  const auto naive = std::find_if(a.settings.begin(), a.settings.end(), [](const SweepSetting& s) {
    return s.scene == "cornell" && s.variant == "transfer" && s.threads == 2 && s.queue == "naive";
  });
  ASSERT_NE(naive, a.settings.end());
  EXPECT_EQ(naive->id.rfind("cornell.transfer.t2.queue-naive.", 0), 0u) << naive->id;
  EXPECT_EQ(naive->id.size(), std::string("cornell.transfer.t2.queue-naive.").size() + 8);

  // Listing order and repetitions do not change ids; a solve option does.
  const SweepPlan reordered = ExpandPlan(Parse(R"({"scenes": ["furnace", "cornell"],
      "variants": ["transfer", "sequential"], "threads": [2, 1], "queue": ["optimized", "naive"],
      "repetitions": 5})"));
  std::set<std::string> ids_a, ids_r;
  for (const SweepSetting& s : a.settings) ids_a.insert(s.id);
  for (const SweepSetting& s : reordered.settings) ids_r.insert(s.id);
  EXPECT_EQ(ids_a, ids_r);
  const SweepPlan finer = ExpandPlan(Parse(R"({"scenes": ["cornell"], "variants": ["sequential"],
      "solve": {"epsilon": 1e-4}})"));
  EXPECT_EQ(ids_a.count(finer.settings[0].id), 0u);
  EXPECT_EQ(finer.settings[0].id.rfind("cornell.sequential.t1.", 0), 0u);
}

TEST(SweepPlan, ThreadRangesSeedsAndMatricesMerge) {
  const SweepConfig c = Parse(R"({
    "scenes": "cornell", "variants": ["sequential", "emitter"], "order_seed": [0, 3],
    "matrix": [{"threads": "1..nproc"}, {"variants": "sequential", "repetitions": 3,
                                          "cachegrind": true}]})",
                              4);
  const SweepPlan plan = ExpandPlan(c);
  // sequential seeds 0 and 3 (merged across both matrices), emitter on 1..4 threads, seed 0.
  ASSERT_EQ(plan.settings.size(), 6u);
  std::vector<int> emitter_threads;
  for (const SweepSetting& s : plan.settings) {
    if (s.variant == "emitter") {
      emitter_threads.push_back(s.threads);
      EXPECT_EQ(s.order_seed, 0);
    } else {
      EXPECT_EQ(s.repetitions, 3) << s.id;
      EXPECT_TRUE(s.cachegrind) << s.id;
    }
  }
  EXPECT_EQ(emitter_threads, (std::vector<int>{1, 2, 3, 4}));
  // 2 sequential x 3 + 4 emitter x 1 runs, then one cachegrind run per sequential setting.
  ASSERT_EQ(plan.runs.size(), 12u);
  EXPECT_TRUE(plan.runs[10].cachegrind);
  EXPECT_TRUE(plan.runs[11].cachegrind);
  EXPECT_EQ(plan.runs[11].id.substr(plan.runs[11].id.size() - 11), ".cachegrind");
  EXPECT_FALSE(plan.runs[9].cachegrind);
}

TEST(SweepPlan, ReceiverDetailBecomesItsFlag) {
  const SweepConfig c = Parse(R"({"scenes": ["cornell"], "variants": ["sequential"],
    "solve": {"receiver_detail": 0.03}})");
  const std::vector<std::string> args = ExpandPlan(c).settings.at(0).SolveArgs();
  const auto flag = std::find(args.begin(), args.end(), "--receiver-detail");
  ASSERT_NE(flag, args.end());
  ASSERT_NE(flag + 1, args.end());
  EXPECT_EQ(std::stod(*(flag + 1)), 0.03);
}

TEST(SweepPlan, SolveArgumentsAndPlanRoundTrip) {
  const SweepConfig c = Parse(R"({"scenes": ["office-floor:rooms=2"],
    "solve": {"order": 1, "epsilon": 1.5e-6, "convergence": 0.9, "cull": false},
    "variants": ["transfer"], "threads": 2, "lures": false, "extra_args": ["--max-shots", "9"]})");
  const SweepPlan plan = ExpandPlan(c);
  ASSERT_EQ(plan.settings.size(), 1u);
  const std::vector<std::string> args = plan.settings[0].SolveArgs();
  const std::vector<std::string> want = {"solve",
                                         "office-floor:rooms=2",
                                         "--variant",
                                         "transfer",
                                         "--threads",
                                         "2",
                                         "--lazy-copy",
                                         "on",
                                         "--lures",
                                         "off",
                                         "--arena",
                                         "thread",
                                         "--queue",
                                         "optimized",
                                         "--scheduler",
                                         "paper",
                                         "--pin",
                                         "none",
                                         "--convergence",
                                         "0.9",
                                         "--no-cull",
                                         "--epsilon",
                                         "1.5e-06",
                                         "--order",
                                         "1",
                                         "--max-shots",
                                         "9"};
  EXPECT_EQ(args, want);
  EXPECT_EQ(plan.settings[0].id.rfind("office-floor_rooms_2.transfer.t2.lures-off.", 0), 0u);

  const SweepPlan back = PlanFromJson(PlanJson(c, plan));
  ASSERT_EQ(back.runs.size(), plan.runs.size());
  EXPECT_EQ(back.settings[0].SolveArgs(), args);
  EXPECT_EQ(back.runs[0].id, plan.runs[0].id);
  EXPECT_EQ(PlanJson(c, plan)["config_hash"], c.hash);
}

TEST(SweepConfig, HashIgnoresLayoutAndDescription) {
  EXPECT_EQ(
      Parse(R"({"scenes": ["cornell"], "variants": ["sequential"]})").hash,
      Parse("{\"description\": \"x\",\n \"variants\": \"sequential\", \"scenes\": \"cornell\"}")
          .hash);
  EXPECT_NE(Parse(R"({"scenes": ["cornell"], "variants": ["sequential"]})").hash,
            Parse(R"({"scenes": ["cornell"], "variants": ["sequential"], "repetitions": 2})").hash);
}

TEST(SweepConfig, ErrorsNameTheJsonPath) {
  const std::string base = R"("scenes": ["cornell"], "variants": ["sequential"])";
  EXPECT_EQ(ErrorOf("{" + base + R"(, "matrix": {"threads": [1, 2, 0]}})"),
            "config.json:1:82: /matrix/threads/2: expected a positive integer (at most 1024)");
  EXPECT_NE(ErrorOf("{" + base + R"(, "matrix": [{}, {"threads": [1, "x"]}]})")
                .find("/matrix/1/threads/1: expected a positive integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "treads": 2})").find(": /treads: unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"scenes": ["cornell", "no-such-scene"], "variants": ["sequential"]})")
                .find("/scenes/1: unknown scene 'no-such-scene'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"scenes": ["office-floor:rums=2"], "variants": ["sequential"]})")
                .find("/scenes/0: scene 'office-floor' has no parameter 'rums'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"scenes": ["cornell"], "variants": ["sequential", "magic"]})")
                .find("/variants/1: unknown value 'magic'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "solve": {"epsilon": -1}})")
                .find("/solve/epsilon: expected a positive number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "solve": {"receiver_detail": 2}})")
                .find("/solve/receiver_detail: expected a number in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "solve": {"sibling_share": -0.5}})")
                .find("/solve/sibling_share: expected a number in [0, 100]"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "solve": [{}, {"ordr": 1}]})")
                .find("/solve/1/ordr: unknown solve option"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "arena": ["thread", "tcmalloc"]})")
                .find("/arena/1: expected an arena"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("{" + base + R"(, "scheduler": "fifo"})").find("/scheduler: unknown scheduler"),
      std::string::npos);
  // A scheduler that does not schedule a variant of its matrix.
  EXPECT_NE(ErrorOf(R"({"scenes": ["cornell"], "variants": ["emitter"], "scheduler": "tbb"})")
                .find("/scheduler: scheduler 'tbb' does not schedule variant 'emitter'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + R"(, "lures": "maybe"})").find("/lures: expected"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"variants": ["sequential"]})").find("/: no \"scenes\""), std::string::npos);
  EXPECT_NE(ErrorOf("{" + base + ", \"repetitions\": 1, \"repetitions\": 2}")
                .find("/repetitions: key given twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("{\"scenes\": [").find("config.json:1:"), std::string::npos);
  EXPECT_NE(ErrorOf("{\"scenes\": [").find("not valid JSON"), std::string::npos);
}

// Written to a log (not a terminal), a long run is not silent: a line when each run ends,
// and one per heartbeat while it goes on, naming it and how long it has run.
TEST(SweepProgress, InALogALongRunSaysItIsStillRunning) {
  const SweepPlan plan = ExpandPlan(Parse(kMatrix));
  std::vector<int> pending;
  for (size_t i = 0; i < plan.runs.size(); ++i) pending.push_back(static_cast<int>(i));
  char* text = nullptr;
  size_t size = 0;
  FILE* log = open_memstream(&text, &size);
  ASSERT_NE(log, nullptr);
  {
    SweepProgress progress(plan, pending, false, log, std::chrono::milliseconds(500));
    progress.Start(0);
    progress.Tick();  // too soon: nothing
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    progress.Tick();
    progress.Tick();  // within the next heartbeat: nothing more
    progress.Finish(0, true, 0.05, "done");
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    progress.Tick();  // between runs: nothing
  }
  std::fclose(log);
  const std::string out(text, size);
  std::free(text);
  const std::string id = plan.runs[0].id, total = std::to_string(plan.runs.size());
  const std::string heartbeat = "sweep: [0/" + total + "] " + id + ": running for ";
  const std::string finished = "sweep: [1/" + total + "] " + id + ": done, 0.05 s, ETA " +
                               FormatDuration(0.05 * (plan.runs.size() - 1)) + "\n";
  // One heartbeat (its "for 1s" depends on the clock), then the line of the finished run.
  ASSERT_EQ(out.rfind(heartbeat, 0), 0u) << out;
  EXPECT_EQ(out.find(heartbeat, 1), std::string::npos) << out;
  const size_t newline = out.find('\n');
  ASSERT_NE(newline, std::string::npos) << out;
  EXPECT_NE(out.substr(0, newline).find(", ETA ?"), std::string::npos) << out;
  EXPECT_EQ(out.substr(newline + 1), finished) << out;
}

}  // namespace
}  // namespace hrad
