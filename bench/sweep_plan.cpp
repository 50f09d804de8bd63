// Plan expansion and stable run ids.
#include "bench/sweep_plan.h"

#include <algorithm>
#include <charconv>
#include <map>

namespace hrad {
namespace {

using nlohmann::json;

// A scene spec or path as a file-name-safe word: "office-floor:rooms=2" -> "office-floor_rooms_2".
std::string Slug(const std::string& scene) {
  std::string s = scene;
  if (const size_t slash = s.find_last_of('/'); slash != std::string::npos) s = s.substr(slash + 1);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
  return s.empty() ? "scene" : s;
}

std::string FormatNumber(const json& v) {
  if (v.is_number_float()) {  // the shortest text that reads back as the same double
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v.get<double>());
    return std::string(buf, r.ptr);
  }
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// What identifies the computation (not how often or how long it may run).
json IdentityJson(const SweepSetting& s) {
  json j = {{"scene", s.scene_arg}, {"solve", s.solve},           {"variant", s.variant},
            {"threads", s.threads}, {"lazy_copy", s.lazy_copy},   {"lures", s.lures},
            {"arena", s.arena},     {"queue", s.queue},           {"scheduler", s.scheduler},
            {"pin", s.pin},         {"order_seed", s.order_seed}, {"extra_args", s.extra_args}};
  // Only when not the default: a setting made before batches existed keeps its identity.
  if (s.batches != "on") j["batches"] = s.batches;
  return j;
}

std::string MakeId(const SweepSetting& s) {
  std::string id = Slug(s.scene) + "." + s.variant + ".t" + std::to_string(s.threads);
  if (s.lazy_copy != "on") id += ".lazy_copy-" + s.lazy_copy;
  if (s.lures != "on") id += ".lures-" + s.lures;
  if (s.arena != "thread") id += ".arena-" + s.arena;
  if (s.queue != "optimized") id += ".queue-" + s.queue;
  if (s.scheduler != "paper") id += ".scheduler-" + s.scheduler;
  if (s.batches != "on") id += ".batches-" + s.batches;
  if (s.pin != "none") id += ".pin-" + s.pin;
  if (s.order_seed != 0) id += ".seed" + std::to_string(s.order_seed);
  return id + "." + HashHex(IdentityJson(s).dump()).substr(0, 8);
}

}  // namespace

std::vector<std::string> SweepSetting::SolveArgs() const {
  std::vector<std::string> a = {"solve", scene_arg,   "--variant",
                                variant, "--threads", std::to_string(threads)};
  if (variant != "sequential") {
    a.insert(a.end(), {"--lazy-copy", lazy_copy, "--lures", lures, "--arena", arena, "--queue",
                       queue, "--scheduler", scheduler});
    if (batches != "on") a.insert(a.end(), {"--batches", batches});
  }
  a.insert(a.end(), {"--pin", pin});
  if (order_seed != 0) a.insert(a.end(), {"--order-seed", std::to_string(order_seed)});
  for (const auto& [key, value] : solve.items()) {
    if (key == "force_effects") {
      if (value.get<bool>()) a.push_back("--force-effects");
    } else if (key == "cull") {
      if (!value.get<bool>()) a.push_back("--no-cull");
    } else {
      std::string flag = "--" + key;
      std::replace(flag.begin(), flag.end(), '_', '-');
      a.insert(a.end(), {flag, FormatNumber(value)});
    }
  }
  a.insert(a.end(), extra_args.begin(), extra_args.end());
  return a;
}

std::string SweepSetting::ProblemKey() const {
  return json{{"scene", scene_arg}, {"solve", solve}, {"extra_args", extra_args}}.dump();
}

std::string SweepSetting::AllButThreadsKey() const {
  json j = IdentityJson(*this);
  j.erase("threads");
  return j.dump();
}

json SweepSetting::ToJson() const {
  json j = IdentityJson(*this);
  j["id"] = id;
  j["scene"] = scene;
  j["scene_arg"] = scene_arg;
  j["repetitions"] = repetitions;
  j["time_limit_seconds"] = time_limit_seconds;
  j["cachegrind"] = cachegrind;
  j["cachegrind_time_limit_seconds"] = cachegrind_time_limit_seconds;
  return j;
}

SweepSetting SweepSetting::FromJson(const json& j) {
  SweepSetting s;
  s.id = j.at("id");
  s.scene = j.at("scene");
  s.scene_arg = j.value("scene_arg", s.scene);
  s.solve = j.value("solve", json::object());
  s.variant = j.at("variant");
  s.threads = j.value("threads", 1);
  s.lazy_copy = j.value("lazy_copy", "on");
  s.lures = j.value("lures", "on");
  s.arena = j.value("arena", "thread");
  s.queue = j.value("queue", "optimized");
  s.scheduler = j.value("scheduler", "paper");
  s.batches = j.value("batches", "on");
  s.pin = j.value("pin", "none");
  s.order_seed = j.value("order_seed", int64_t{0});
  s.extra_args = j.value("extra_args", std::vector<std::string>{});
  s.repetitions = j.value("repetitions", 1);
  s.time_limit_seconds = j.value("time_limit_seconds", 600.0);
  s.cachegrind = j.value("cachegrind", false);
  s.cachegrind_time_limit_seconds = j.value("cachegrind_time_limit_seconds", 3600.0);
  return s;
}

SweepPlan ExpandPlan(const SweepConfig& config) {
  SweepPlan plan;
  std::map<std::string, int> by_id;
  for (const SweepMatrix& m : config.matrices) {
    for (size_t sc = 0; sc < m.scenes.size(); ++sc)
      for (const json& solve : m.solves)
        for (const std::string& variant : m.variants)
          for (const std::string& lazy : m.lazy_copy)
            for (const std::string& lures : m.lures)
              for (const std::string& arena : m.arena)
                for (const std::string& queue : m.queue)
                  for (const std::string& scheduler : m.scheduler)
                    for (const std::string& batches : m.batches)
                      for (const std::string& pin : m.pin)
                        for (int64_t seed : m.order_seed)
                          for (int threads : m.threads) {
                            SweepSetting s;
                            s.scene = m.scenes[sc];
                            s.scene_arg = m.scene_args[sc];
                            s.solve = solve;
                            s.variant = variant;
                            s.pin = pin;
                            s.extra_args = m.extra_args;
                            s.repetitions = m.repetitions;
                            s.time_limit_seconds = m.time_limit_seconds;
                            s.cachegrind = m.cachegrind;
                            s.cachegrind_time_limit_seconds = m.cachegrind_time_limit_seconds;
                            if (variant == "sequential") {
                              s.order_seed = seed;  // the mechanisms stay at their defaults
                            } else {
                              if (seed != 0) continue;
                              // Only the transfer level has a task manager to batch.
                              if (batches != "on" && variant != "transfer") continue;
                              s.threads = threads;
                              s.lazy_copy = lazy;
                              s.lures = lures;
                              s.arena = arena;
                              s.queue = queue;
                              s.scheduler = scheduler;
                              s.batches = batches;
                            }
                            s.id = MakeId(s);
                            auto [it, fresh] = by_id.emplace(s.id, int(plan.settings.size()));
                            if (fresh) {
                              plan.settings.push_back(std::move(s));
                              continue;
                            }
                            SweepSetting& kept = plan.settings[it->second];
                            kept.repetitions = std::max(kept.repetitions, s.repetitions);
                            kept.cachegrind = kept.cachegrind || s.cachegrind;
                            kept.time_limit_seconds =
                                std::max(kept.time_limit_seconds, s.time_limit_seconds);
                          }
  }
  int most = 0;
  for (const SweepSetting& s : plan.settings) most = std::max(most, s.repetitions);
  // Round-robin: repetition 0 of every configuration, then repetition 1, ...
  for (int r = 0; r < most; ++r)
    for (size_t i = 0; i < plan.settings.size(); ++i)
      if (r < plan.settings[i].repetitions)
        plan.runs.push_back({plan.settings[i].id + ".r" + std::to_string(r), int(i), r, false});
  for (size_t i = 0; i < plan.settings.size(); ++i)
    if (plan.settings[i].cachegrind)
      plan.runs.push_back({plan.settings[i].id + ".cachegrind", int(i), 0, true});
  return plan;
}

json PlanJson(const SweepConfig& config, const SweepPlan& plan) {
  json settings = json::array();
  for (size_t i = 0; i < plan.settings.size(); ++i) {
    json s = plan.settings[i].ToJson();
    json runs = json::array();
    for (const PlannedRun& r : plan.runs)
      if (r.setting == int(i)) runs.push_back(r.id);
    s["runs"] = runs;
    settings.push_back(s);
  }
  json order = json::array();
  for (const PlannedRun& r : plan.runs) order.push_back(r.id);
  return {{"config_hash", config.hash},
          {"config_source", config.source},
          {"description", config.description},
          {"config", config.normalized},
          {"settings", settings},
          {"run_order", order}};
}

SweepPlan PlanFromJson(const json& j) {
  SweepPlan plan;
  std::map<std::string, int> setting_of_run;
  for (const json& s : j.at("settings")) {
    const int index = int(plan.settings.size());
    plan.settings.push_back(SweepSetting::FromJson(s));
    for (const json& r : s.value("runs", json::array()))
      setting_of_run[r.get<std::string>()] = index;
  }
  for (const json& r : j.value("run_order", json::array())) {
    const std::string id = r.get<std::string>();
    const auto it = setting_of_run.find(id);
    if (it == setting_of_run.end()) continue;
    PlannedRun run{id, it->second, 0, false};
    const std::string tail = id.substr(id.find_last_of('.') + 1);
    if (tail == "cachegrind")
      run.cachegrind = true;
    else if (tail.size() > 1 && tail[0] == 'r')
      run.repetition = std::stoi(tail.substr(1));
    plan.runs.push_back(run);
  }
  return plan;
}

}  // namespace hrad
