// Summary arithmetic. Per configuration every quantity is the median over its successful
// runs, taken quantity by quantity; cumulated complete = P * median wall, lock = median of
// the runs' summed lock waits, corrected = complete - lock.
#include "bench/sweep_summary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <vector>

#include "bench/answer_deviation.h"
#include "bench/topology.h"

namespace hrad {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Num(const json& j, const char* pointer) {
  const json::json_pointer p(pointer);
  if (!j.contains(p)) return kNaN;
  const json& v = j.at(p);
  return v.is_number() ? v.get<double>() : kNaN;
}

// NaN is written as null.
json Value(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

struct RunMetrics {
  double wall = kNaN, process_wall = kNaN, lock = kNaN, idle_task = kNaN, idle_barrier = kNaN,
         busy = kNaN, shots = kNaN, elements = kNaN, leaves = kNaN, rays = kNaN, convergence = kNaN,
         in_use = kNaN, reserved = kNaN, utilisation = kNaN, peak_rss = kNaN, l1 = kNaN, l2 = kNaN;
  bool papi = false;
  // class -> wait seconds, hold seconds, acquisitions, contended
  std::map<std::string, std::array<double, 4>> locks;
  // The run's time account (its "accounting"), flattened: bucket -> seconds summed over the
  // workers ("phase/transfer", "lock_wait/receiver", "setup", ...), and unaccounted_share.
  std::map<std::string, double> account;
};

RunMetrics Metrics(const json& r) {
  RunMetrics m;
  m.wall = Num(r, "/stats/wall_seconds");
  m.process_wall = Num(r, "/sweep/process_wall_seconds");
  m.shots = Num(r, "/stats/shooting_iterations");
  m.elements = Num(r, "/stats/elements");
  m.leaves = Num(r, "/stats/leaves");
  m.rays = Num(r, "/stats/visibility_rays");
  m.convergence = Num(r, "/stats/convergence");
  m.in_use = Num(r, "/memory/element_bytes_in_use");
  m.reserved = Num(r, "/memory/element_bytes_reserved");
  m.utilisation = m.reserved > 0 ? m.in_use / m.reserved : kNaN;
  m.peak_rss = Num(r, "/memory/peak_rss_bytes");
  const double hz = Num(r, "/cycles_per_second");
  if (hz > 0 && r.contains("locks") && r["locks"].is_array()) {
    m.lock = 0;
    for (const json& l : r["locks"]) {
      const double wait = l.value("wait_cycles", 0.0) / hz;
      m.lock += wait;
      m.locks[l.value("class", "?")] = {wait, l.value("hold_cycles", 0.0) / hz,
                                        l.value("acquisitions", 0.0), l.value("contended", 0.0)};
    }
  }
  if (hz > 0 && r.contains("threads") && r["threads"].is_array()) {
    m.idle_task = m.idle_barrier = m.busy = 0;
    for (const json& t : r["threads"]) {
      m.idle_task += t.value("idle_task_cycles", 0.0) / hz;
      m.idle_barrier += t.value("idle_barrier_cycles", 0.0) / hz;
      m.busy += t.value("busy_cycles", 0.0) / hz;
    }
  }
  if (r.contains("accounting") && r["accounting"].is_object()) {
    const auto bucket = [](std::string key) {
      if (key.ends_with("_seconds")) key.resize(key.size() - 8);
      return key;
    };
    for (const auto& [key, value] : r["accounting"].items()) {
      if (value.is_number()) m.account[bucket(key)] = value.get<double>();
      if (value.is_object())  // phase_seconds, lock_wait_seconds: per phase, per lock class
        for (const auto& [sub, v] : value.items())
          if (v.is_number()) m.account[bucket(key) + "/" + sub] = v.get<double>();
    }
  }
  if (r.contains("papi") && r["papi"].value("available", false)) {
    m.papi = true;
    m.l1 = Num(r, "/papi/l1_hit_rate");
    m.l2 = Num(r, "/papi/l2_hit_rate");
  }
  return m;
}

template <typename Get>
double MedianOf(const std::vector<RunMetrics>& runs, Get get) {
  std::vector<double> v;
  for (const RunMetrics& m : runs) v.push_back(get(m));
  return Median(v);
}

struct Group {
  std::vector<const json*> ok;  // successful runs, by repetition
  std::vector<RunMetrics> metrics;
  json failures = json::array();
  int under_load = 0;
  const json* cachegrind = nullptr;
  double median_wall = kNaN, median_elements = kNaN;
};

// The machine a run ran on: its "sweep" section's (since the Slurm sweeps), else its
// topology's class, else "unknown".
std::string MachineOf(const json& r) {
  if (r.contains("sweep") && r["sweep"].contains("machine")) return r["sweep"].value("machine", "");
  if (r.contains("topology") && r["topology"].is_object()) return MachineClass(r["topology"]);
  return "unknown";
}

// Per setting, the runs of each machine: runs from different kinds of node are never pooled.
using Groups = std::vector<std::map<std::string, Group>>;

Groups GroupRuns(const SweepPlan& plan, const std::map<std::string, json>& runs) {
  Groups groups(plan.settings.size());
  // Runs that do not say where they ran (failed runs of sweeps before machines were
  // recorded) go with the machine of all the others when there is only one.
  std::set<std::string> known;
  for (const auto& [id, r] : runs)
    if (const std::string m = MachineOf(r); m != "unknown") known.insert(m);
  for (const PlannedRun& p : plan.runs) {
    const auto it = runs.find(p.id);
    if (it == runs.end()) continue;
    const json& r = it->second;
    std::string machine = MachineOf(r);
    if (machine == "unknown" && known.size() == 1) machine = *known.begin();
    Group& g = groups[p.setting][machine];
    const bool ok = r["sweep"].value("status", "") == "ok";
    if (!ok) {
      g.failures.push_back({{"id", p.id}, {"reason", r["sweep"].value("reason", "?")}});
      continue;
    }
    if (p.cachegrind) {
      g.cachegrind = &r;
      continue;
    }
    g.ok.push_back(&r);
    g.metrics.push_back(Metrics(r));
    if (r["sweep"].value(json::json_pointer("/load/under_load"), false)) ++g.under_load;
  }
  for (auto& by_machine : groups)
    for (auto& [machine, g] : by_machine) {
      g.median_wall = MedianOf(g.metrics, [](const RunMetrics& m) { return m.wall; });
      g.median_elements = MedianOf(g.metrics, [](const RunMetrics& m) { return m.elements; });
    }
  return groups;
}

// The group of `setting` on `machine`; an empty one when it has no runs there.
const Group& GroupOf(const Groups& groups, int setting, const std::string& machine) {
  static const Group kNone;
  if (setting < 0) return kNone;
  const auto it = groups[setting].find(machine);
  return it == groups[setting].end() ? kNone : it->second;
}

json Deviation(const Group& g, const Group& ref) {
  if (ref.ok.empty() || g.ok.empty()) return nullptr;
  AnswerDeviation worst;
  int compared = 0;
  std::string why;
  for (const json* r : g.ok) {
    const std::optional<AnswerDeviation> d = CompareAnswers(*ref.ok.front(), *r, &why);
    if (!d) continue;
    ++compared;
    worst.channels = d->channels;
    worst.beyond_tolerance = std::max(worst.beyond_tolerance, d->beyond_tolerance);
    worst.worst = std::max(worst.worst, d->worst);
    worst.worst_at_1_percent_power =
        std::max(worst.worst_at_1_percent_power, d->worst_at_1_percent_power);
    worst.power_weighted_mean = std::max(worst.power_weighted_mean, d->power_weighted_mean);
  }
  if (compared == 0) return {{"available", false}, {"reason", why}};
  json j = worst.ToJson();
  j["runs_compared"] = compared;
  j["against"] = (*ref.ok.front())["sweep"].value("id", "");
  j["of_runs"] = "worst over this configuration's runs";
  return j;
}

json Cache(const Group& g) {
  json measured = nullptr;
  if (!g.metrics.empty() &&
      std::all_of(g.metrics.begin(), g.metrics.end(), [](const RunMetrics& m) { return m.papi; }))
    measured = {
        {"simulated", false},
        {"source", "PAPI"},
        {"l1_hit_rate", Value(MedianOf(g.metrics, [](const RunMetrics& m) { return m.l1; }))},
        {"l2_hit_rate", Value(MedianOf(g.metrics, [](const RunMetrics& m) { return m.l2; }))}};
  json simulated = nullptr;
  if (g.cachegrind && g.cachegrind->contains("cachegrind"))
    simulated = (*g.cachegrind)["cachegrind"];
  json out = !measured.is_null() ? measured : simulated;
  if (out.is_null()) {
    std::string reason = "no PAPI counters here, and no cachegrind run";
    if (!g.ok.empty()) {
      const json& papi = (*g.ok.front()).value("papi", json::object());
      if (papi.contains("reason"))
        reason = "PAPI: " + papi["reason"].get<std::string>() +
                 "; no cachegrind run (\"cachegrind\": true runs one)";
    }
    return {{"available", false}, {"reason", reason}};
  }
  if (!measured.is_null() && !simulated.is_null()) out["simulated_too"] = simulated;
  return out;
}

}  // namespace

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int SequentialReference(const SweepPlan& plan, int setting) {
  const SweepSetting& s = plan.settings[setting];
  int best = -1, best_rank = 3;
  for (size_t i = 0; i < plan.settings.size(); ++i) {
    const SweepSetting& c = plan.settings[i];
    if (c.variant != "sequential" || c.order_seed != 0 || c.ProblemKey() != s.ProblemKey())
      continue;
    const int rank = c.pin == s.pin ? 0 : c.pin == "none" ? 1 : 2;
    if (rank < best_rank) best = int(i), best_rank = rank;
  }
  return best;
}

int OneThreadReference(const SweepPlan& plan, int setting) {
  const SweepSetting& s = plan.settings[setting];
  for (size_t i = 0; i < plan.settings.size(); ++i)
    if (plan.settings[i].threads == 1 &&
        plan.settings[i].AllButThreadsKey() == s.AllButThreadsKey())
      return int(i);
  return -1;
}

json SummarizeSweep(const SweepPlan& plan, const std::map<std::string, json>& runs) {
  const Groups groups = GroupRuns(plan, runs);
  json configurations = json::array();
  std::set<std::string> all_machines;
  int planned = 0, ok = 0, failed = 0, under_load = 0;
  for (size_t i = 0; i < plan.settings.size(); ++i) {
    const SweepSetting& s = plan.settings[i];
    planned += s.repetitions;
    std::vector<std::string> machines;
    for (const auto& [machine, unused] : groups[i]) machines.push_back(machine);
    if (machines.empty()) machines.push_back("");  // no run yet
    for (const std::string& machine : machines) {
      if (!machine.empty()) all_machines.insert(machine);
      const Group& g = GroupOf(groups, int(i), machine);
      ok += int(g.ok.size());
      failed += int(g.failures.size());
      under_load += g.under_load;
      json c = s.ToJson();
      c["machine"] = machine.empty() ? json(nullptr) : json(machine);
      c.erase("scene_arg");
      c.erase("cachegrind_time_limit_seconds");
      c.erase("time_limit_seconds");
      c["runs"] = {{"planned", s.repetitions},
                   {"ok", g.ok.size()},
                   {"failed", g.failures.size()},
                   {"under_load", g.under_load},
                   {"failures", g.failures}};
      const auto& m = g.metrics;
      const double wall = g.median_wall;
      double min = kNaN, max = kNaN;
      for (const RunMetrics& r : m) {
        if (!std::isfinite(r.wall)) continue;
        min = std::isfinite(min) ? std::min(min, r.wall) : r.wall;
        max = std::isfinite(max) ? std::max(max, r.wall) : r.wall;
      }
      c["wall_seconds"] = {{"median", Value(wall)},
                           {"min", Value(min)},
                           {"max", Value(max)},
                           {"spread", Value(wall > 0 ? (max - min) / wall : kNaN)}};
      c["process_seconds_median"] =
          Value(MedianOf(m, [](const RunMetrics& r) { return r.process_wall; }));

      const int seq = SequentialReference(plan, int(i));
      const int one = OneThreadReference(plan, int(i));
      const Group& seq_group = GroupOf(groups, seq, machine);  // on the same machine only
      const double t_seq = seq_group.median_wall;
      const double t_one = GroupOf(groups, one, machine).median_wall;
      const double p = s.threads;
      c["sequential_reference"] = seq >= 0 ? json(plan.settings[seq].id) : json(nullptr);
      c["one_thread_reference"] = one >= 0 ? json(plan.settings[one].id) : json(nullptr);
      c["speedup_vs_sequential"] = Value(t_seq / wall);
      c["speedup_vs_one_thread"] = Value(t_one / wall);
      c["efficiency"] = Value(t_seq / wall / p);
      c["efficiency_vs_one_thread"] = Value(t_one / wall / p);
      const double seq_elements = seq_group.median_elements;
      const double element_diff = g.median_elements / seq_elements - 1;
      c["elements_vs_sequential"] = Value(element_diff);
      c["speedup_note"] = nullptr;
      if (std::isfinite(element_diff) && std::abs(element_diff) > 0.01) {
        char note[160];
        std::snprintf(note, sizeof note,
                      "elements differ from sequential by %+.1f %%: the speed-up compares "
                      "different work",
                      100 * element_diff);
        c["speedup_note"] = note;
      }

      const double lock = MedianOf(m, [](const RunMetrics& r) { return r.lock; });
      const double complete = p * wall;
      c["cumulated_seconds"] = {{"complete", Value(complete)},
                                {"lock", Value(lock)},
                                {"corrected", Value(complete - lock)}};
      c["idle_task_seconds"] = Value(MedianOf(m, [](const RunMetrics& r) { return r.idle_task; }));
      c["idle_barrier_seconds"] =
          Value(MedianOf(m, [](const RunMetrics& r) { return r.idle_barrier; }));
      c["busy_seconds"] = Value(MedianOf(m, [](const RunMetrics& r) { return r.busy; }));
      json locks = json::object();
      if (!m.empty())
        for (const auto& [cls, unused] : m.front().locks) {
          auto field = [&, name = cls](int k) {
            return Value(MedianOf(m, [&](const RunMetrics& r) {
              const auto it = r.locks.find(name);
              return it == r.locks.end() ? kNaN : it->second[k];
            }));
          };
          locks[cls] = {{"wait_seconds", field(0)},
                        {"hold_seconds", field(1)},
                        {"acquisitions", field(2)},
                        {"contended", field(3)}};
        }
      c["locks"] = locks;
      json account = json::object();
      if (!m.empty())
        for (const auto& [bucket, unused] : m.front().account)
          account[bucket] = Value(MedianOf(m, [&, name = bucket](const RunMetrics& r) {
            const auto it = r.account.find(name);
            return it == r.account.end() ? kNaN : it->second;
          }));
      c["accounting"] = account;
      c["shots"] = Value(MedianOf(m, [](const RunMetrics& r) { return r.shots; }));
      c["elements"] = Value(g.median_elements);
      c["leaves"] = Value(MedianOf(m, [](const RunMetrics& r) { return r.leaves; }));
      c["rays"] = Value(MedianOf(m, [](const RunMetrics& r) { return r.rays; }));
      c["convergence"] = Value(MedianOf(m, [](const RunMetrics& r) { return r.convergence; }));
      c["cache"] = Cache(g);
      c["memory"] = {
          {"element_bytes_in_use",
           Value(MedianOf(m, [](const RunMetrics& r) { return r.in_use; }))},
          {"element_bytes_reserved",
           Value(MedianOf(m, [](const RunMetrics& r) { return r.reserved; }))},
          {"utilisation", Value(MedianOf(m, [](const RunMetrics& r) { return r.utilisation; }))},
          {"peak_rss_bytes", Value(MedianOf(m, [](const RunMetrics& r) { return r.peak_rss; }))}};
      c["answer_deviation"] = seq >= 0 ? Deviation(g, seq_group) : json(nullptr);
      configurations.push_back(c);
    }
  }
  json notes = json::array();
  if (under_load > 0)
    notes.push_back(std::to_string(under_load) + " of " + std::to_string(ok) +
                    " runs were taken under load (other processes above 10 % of a core): "
                    "compare medians, rerun on a quiet machine before publishing");
  if (all_machines.size() > 1)
    notes.push_back("runs from " + std::to_string(all_machines.size()) +
                    " kinds of machine: one configuration entry per machine (\"machine\"), "
                    "speed-ups against references on the same machine only");
  return {{"hrad_version", HRAD_VERSION},
          {"notes", notes},
          {"machines", std::vector<std::string>(all_machines.begin(), all_machines.end())},
          {"runs",
           {{"planned", planned},
            {"ok", ok},
            {"failed", failed},
            {"missing", planned - ok - failed < 0 ? 0 : planned - ok - failed},
            {"under_load", under_load}}},
          {"definitions",
           {{"wall_seconds", "the solve's own wall time (stats.wall_seconds), over ok runs"},
            {"machine",
             "the machine class (CPU model, the node's PUs, L1d and L2 sizes) of this entry's "
             "runs: a configuration run on several kinds of machine has one entry per kind, "
             "each with the configuration's planned repetitions (runs.planned at the top "
             "counts each configuration once)"},
            {"speedup_vs_sequential",
             "median wall of the sequential reference on the same machine / median wall"},
            {"efficiency", "speedup_vs_sequential / threads"},
            {"cumulated_seconds",
             "complete = threads * median wall; lock = median over runs of the summed lock "
             "waits (locks[].wait_cycles / cycles_per_second); corrected = complete - lock"},
            {"idle_task_seconds", "median over runs of the workers' summed idle-for-tasks time"},
            {"accounting",
             "medians over runs of each run's time account (result JSON \"accounting\"): "
             "seconds summed over the workers per bucket (phase/..., lock_wait/..., setup, "
             "startup, idle_task, final_barrier, wrap_up), threads_x_wall, accounted and "
             "unaccounted_share"},
            {"answer_deviation",
             "as analysis/compare_surfaces.py, against the sequential "
             "reference's first run; worst over this configuration's runs"}}},
          {"configurations", configurations}};
}

}  // namespace hrad
