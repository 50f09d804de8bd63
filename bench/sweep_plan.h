// A sweep's plan: its matrices expanded into configurations, and the runs in the order they
// go (repetitions round-robin over configurations), each with a stable id.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/sweep_config.h"

namespace hrad {

// One configuration: what one `hrad solve` child runs, repetitions aside.
struct SweepSetting {
  std::string id;         // "cornell.transfer.t2.queue-naive.1f3a9c2e": readable, then hashed
  std::string scene;      // as written in the config
  std::string scene_arg;  // as the child gets it
  nlohmann::json solve = nlohmann::json::object();  // solve options given (sweep_config.cpp)
  std::string variant = "sequential";
  int threads = 1;
  std::string lazy_copy = "on", lures = "on", arena = "thread", queue = "optimized",
              scheduler = "paper", pin = "none", batches = "on";
  int64_t order_seed = 0;
  std::vector<std::string> extra_args;
  int repetitions = 1;
  double time_limit_seconds = 600;
  bool cachegrind = false;
  double cachegrind_time_limit_seconds = 3600;

  // `hrad solve` arguments after the program name, without --json and -q.
  std::vector<std::string> SolveArgs() const;
  // What the sequential reference shares: scene, solve options, extra arguments.
  std::string ProblemKey() const;
  // Everything but the thread count: the 1-thread reference shares it.
  std::string AllButThreadsKey() const;

  nlohmann::json ToJson() const;
  static SweepSetting FromJson(const nlohmann::json& j);
};

struct PlannedRun {
  std::string id;  // "<setting id>.r<repetition>" or "<setting id>.cachegrind"
  int setting = 0;
  int repetition = 0;
  bool cachegrind = false;
};

struct SweepPlan {
  std::vector<SweepSetting> settings;
  std::vector<PlannedRun> runs;
};

// Every combination of each matrix's lists, duplicates (by id) merged. `sequential` runs on
// one thread and ignores the mechanisms, so it is one configuration per scene, solve
// options, order seed and pinning; other variants run with order_seed 0 only.
SweepPlan ExpandPlan(const SweepConfig& config);

// plan.json: the config's hash and normalized form, and every setting with its run ids.
nlohmann::json PlanJson(const SweepConfig& config, const SweepPlan& plan);
SweepPlan PlanFromJson(const nlohmann::json& j);

}  // namespace hrad
