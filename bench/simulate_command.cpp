// `hrad simulate`: see simulate_command.h.
#include "bench/simulate_command.h"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bench/output_file.h"
#include "bench/sim_calibration.h"
#include "bench/simulate.h"
#include "bench/trace_file.h"

namespace hrad {
namespace {

// What the model does not know, in every result (the README measures each where it can).
const char* const kLeavesOut[] = {
    "memory bandwidth and cache effects: every piece costs what it cost in the traced run, "
    "at the traced run's thread count",
    "the shooting order's effect on the mesh: the traced run's shots, receivers and "
    "refinement are replayed; a run on P processors would shoot in another order and refine "
    "another mesh",
    "emitter choice: the traced order is kept; a surface still being shot delays the next "
    "selection where the run would choose another (counted: delayed_selections)",
    "lures: a receiver section whose lock is taken runs without it at its traced cost; the "
    "lure's copy and merge are not added",
    "element level: split transfers become 4P equal pieces (the run expands the "
    "refinement's top into 2P to 4P subtrees of unequal cost), the pool's lock is not "
    "modelled, culling rays are shared evenly (worker 0's ray generation and collection "
    "included), and a barrier's waiters all wake one constant latency after the last arrival",
    "lock handoff and wake-up: every contended acquisition and every notify waits a latency "
    "drawn from the handoffs measured on the calibration trace (handoff_quantiles; "
    "independent draws, where the machine's slow wakes may come in runs), and the releaser "
    "pays one constant cost per class for a release that wakes a waiter (wake_cycles) and, "
    "on a shared machine, for every release (release_cycles)",
    "sharing beyond locks: cache-line migration is charged only to critical sections (per "
    "lock class, when the mutex's last holder was another processor, at the cost measured on "
    "the calibration trace's thread count); work outside locks that slows when shared "
    "(memory bandwidth, the emitter's hierarchy read by all) is not",
};

nlohmann::json LockSeconds(const std::array<uint64_t, kLockClasses>& cycles, double hz) {
  nlohmann::json j = nlohmann::json::object();
  for (int c = 0; c < kLockClasses; ++c)
    j[LockClassName(static_cast<LockClass>(c))] = static_cast<double>(cycles[c]) / hz;
  return j;
}

nlohmann::json CalibrationJson(const SimCalibration& c, bool handoff_given) {
  nlohmann::json classes = nlohmann::json::object();
  for (int k = 0; k < kLockClasses; ++k) {
    if (c.same_count[k] + c.other_count[k] == 0) continue;
    classes[LockClassName(static_cast<LockClass>(k))] = {
        {"migration_cycles", c.migration_cycles[k]},
        {"shared_cycles", c.shared_cycles[k]},
        {"hold_after_same_cycles", c.same_hold[k]},
        {"hold_after_other_cycles", c.other_hold[k]},
        {"after_same", c.same_count[k]},
        {"after_other", c.other_count[k]},
        {"wake_cycles", c.wake_cycles[k]},
        {"release_cycles", c.release_cycles[k]},
        {"gap_after_waking_release_cycles", c.after_wake[k]},
        {"gap_after_other_release_cycles", c.after_quiet[k]},
        {"waking_releases", c.woke_count[k]}};
  }
  return {{"from", c.from},
          {"scene", c.scene},
          {"handoff_cycles_measured", c.handoff_cycles},
          {"handoff_median_cycles", c.handoff_median_cycles},
          {"handoff_quantiles", c.handoff_quantiles},
          {"handoffs_past_1ms", c.handoff_outliers},
          {"barrier_wakeup_cycles", c.wakeup_cycles},
          {"barrier_wakeups", c.wakeups},
          {"take_gap_cycles", c.take_gap},
          {"take_gaps", c.take_gaps},
          {"take_cycles", c.take_cycles},
          {"handoff_given", handoff_given},
          {"contended_handoffs", c.handoffs},
          {"lock_classes", classes}};
}

void Require(const std::string& flag, const std::string& asked, const std::string& traced) {
  if (!asked.empty() && asked != traced)
    throw std::invalid_argument(flag + " " + asked + ": the trace ran " + traced +
                                "; simulate it as recorded, or record a trace with " + flag +
                                " " + asked);
}

}  // namespace

CLI::App* AddSimulateCommand(CLI::App& app, SimulateArgs* a) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Replay a trace (hrad solve --trace) on P virtual processors under its "
                  "variant's protocol (results labelled simulated)");
  cmd->add_option("trace", a->trace, "Trace file from hrad solve --trace")->required();
  cmd->add_option("--threads", a->threads, "Virtual processor counts, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--variant", a->variant, "The trace's variant (checked; default: the trace's)");
  cmd->add_option("--queue", a->queue,
                  "Sorted list to simulate: the trace's, or optimized from a naive trace");
  cmd->add_option("--scheduler", a->scheduler, "The trace's scheduler (checked)");
  cmd->add_option("--lures", a->lures, "on|off: the trace's (checked)");
  cmd->add_option("--calibrate", a->calibrate,
                  "A trace on 2+ threads measuring the machine's sharing costs: lock handoff, "
                  "and per lock class cache-line migration, wake-up and (same scene only) "
                  "slow-down; default none");
  cmd->add_option("--handoff-cycles", a->handoff_cycles,
                  "Cycles from a release or notify to the waiter running, one constant "
                  "(default: drawn from the calibration's measured handoffs)");
  cmd->add_option("--json", a->json, "Write the results here")->required();
  cmd->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  return cmd;
}

int RunSimulateCommand(const SimulateArgs& a) {
  if (a.threads.empty()) throw std::invalid_argument("--threads: give at least one count");
  for (int t : a.threads)
    if (t < 1 || t > 4096) throw std::invalid_argument("--threads: counts must be in [1, 4096]");
  if (!a.lures.empty() && a.lures != "on" && a.lures != "off")
    throw std::invalid_argument("--lures must be 'on' or 'off', got '" + a.lures + "'");
  if (!a.queue.empty() && a.queue != "naive" && a.queue != "optimized")
    throw std::invalid_argument("--queue must be naive or optimized, got '" + a.queue + "'");
  PendingOutputs outputs;
  int out = -1;
  try {
    out = outputs.Reserve(a.json);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
  std::string why;
  if (!a.quiet) std::fprintf(stderr, "hrad: reading %s\n", a.trace.c_str());
  std::optional<Trace> trace = ReadTrace(a.trace, &why);
  if (!trace) throw std::invalid_argument(why);
  std::optional<SimWorkload> w = ExtractWorkload(*trace, a.queue, &why);
  if (!w) throw std::invalid_argument(a.trace + ": cannot simulate: " + why);
  std::vector<TraceEvent>().swap(trace->events);  // the workload has what it needs
  Require("--variant", a.variant, w->variant);
  Require("--scheduler", a.scheduler, w->scheduler);
  Require("--lures", a.lures, w->lures ? "on" : "off");
  SimCalibration cal;
  cal.from = "none: no handoff, migration or wake cost (give --calibrate with a trace on 2+ threads)";
  if (!a.calibrate.empty()) {
    std::optional<Trace> other = ReadTrace(a.calibrate, &why);
    if (!other) throw std::invalid_argument("--calibrate: " + why);
    if (other->header.value("variant", "") != w->variant)
      throw std::invalid_argument("--calibrate " + a.calibrate + ": a trace of variant " +
                                  other->header.value("variant", "") + ", not " + w->variant);
    std::optional<SimCalibration> c = Calibrate(*other, &why);
    if (!c) throw std::invalid_argument("--calibrate " + a.calibrate + ": " + why);
    cal = *c;
    cal.from = a.calibrate;
    CalibrateFor(*w, cal);
    if (w->traced_threads > 1) {
      // Its pieces already cost what sharing made them cost: only the handoff (its waits
      // were cut out) is added.
      cal.migration_cycles = {}, cal.wake_cycles = {}, cal.shared_cycles = {};
      cal.release_cycles = {};
      cal.from += " (handoff and barrier wake-up only: the trace's own costs include sharing)";
    }
  }
  SimMachine machine;
  machine.handoff_cycles = a.handoff_cycles >= 0 ? static_cast<uint64_t>(a.handoff_cycles)
                                                 : cal.handoff_cycles;
  if (a.handoff_cycles < 0) machine.handoff_quantiles = cal.handoff_quantiles;
  machine.release_cycles = cal.release_cycles;
  machine.migration_cycles = cal.migration_cycles;
  machine.wake_cycles = cal.wake_cycles;
  machine.shared_cycles = cal.shared_cycles;
  machine.wakeup_cycles = cal.wakeup_cycles;
  machine.take_cycles = cal.take_cycles;
  const double hz = w->cycles_per_second;
  // The engine's checks (a release of a lock not held, a processor never finishing) mean
  // a trace that breaks its protocol: bad input.
  const auto simulate = [&](int threads) {
    try {
      return Simulate(*w, threads, machine);
    } catch (const std::logic_error& e) {
      throw std::invalid_argument(a.trace + ": cannot simulate: the trace does not follow its "
                                  "variant's protocol (" + e.what() + ")");
    }
  };

  // One entry per processor count, named as a sweep summary's configurations are.
  nlohmann::json runs = nlohmann::json::array();
  std::optional<SimResult> base;
  for (int t : a.threads) {
    if (!a.quiet) std::fprintf(stderr, "hrad: simulating %d processor%s\n", t, t == 1 ? "" : "s");
    const SimResult r = simulate(t);
    if (t == 1) base = r;
    uint64_t lock = 0, migration = 0, wake = 0;
    for (uint64_t c : r.counts.lock_wait) lock += c;
    for (uint64_t c : r.counts.migration) migration += c;
    for (uint64_t c : r.counts.wake) wake += c;
    const double complete = t * r.seconds, lock_s = static_cast<double>(lock) / hz;
    const double accounted =
        static_cast<double>(r.counts.compute + r.counts.idle + r.counts.final_barrier + lock +
                            migration + wake + t * w->serial_cycles) / hz;
    nlohmann::json locks = nlohmann::json::object();
    for (int c = 0; c < kLockClasses; ++c)
      locks[LockClassName(static_cast<LockClass>(c))] = {
          {"wait_seconds", static_cast<double>(r.counts.lock_wait[c]) / hz},
          {"sharing_seconds", static_cast<double>(r.counts.migration[c]) / hz},
          {"wake_seconds", static_cast<double>(r.counts.wake[c]) / hz},
          {"acquisitions", r.counts.acquisitions[c]},
          {"contended", r.counts.contended[c]}};
    runs.push_back({{"simulated", true},
                    {"scene", w->scene},
                    {"variant", w->variant},
                    {"queue", w->queue},
                    {"lures", w->lures ? "on" : "off"},
                    {"threads", t},
                    {"wall_seconds", {{"median", r.seconds}}},
                    {"cumulated_seconds",
                     {{"complete", complete}, {"lock", lock_s}, {"corrected", complete - lock_s}}},
                    {"locks", locks},
                    {"busy_seconds", static_cast<double>(r.counts.compute) / hz},
                    {"sharing_seconds", static_cast<double>(migration) / hz},
                    {"wake_seconds", static_cast<double>(wake) / hz},
                    {"idle_task_seconds", static_cast<double>(r.counts.idle) / hz},
                    {"idle_barrier_seconds", static_cast<double>(r.counts.final_barrier) / hz},
                    {"serial_seconds", static_cast<double>(w->serial_cycles) / hz},
                    {"accounted_share", complete > 0 ? accounted / complete : 1.0},
                    {"shots", r.shots},
                    {"transfers", r.transfers},
                    {"lures_taken", r.counts.lures},
                    {"split_transfers", r.splits},
                    {"delayed_selections", r.delayed_selections}});
  }
  if (!base) base = simulate(1);  // speed-ups are against 1 simulated processor
  for (nlohmann::json& j : runs) {
    const double sec = j["wall_seconds"]["median"].get<double>();
    const int t = j["threads"].get<int>();
    j["speedup_vs_one_thread"] = sec > 0 ? base->seconds / sec : 0.0;
    j["efficiency_vs_one_thread"] = sec > 0 ? base->seconds / sec / t : 0.0;
  }
  // The traced run beside the simulation at its own thread count: the model's error there.
  nlohmann::json traced = {{"threads", w->traced_threads},
                           {"measured", true},
                           {"seconds", w->measured_wall_seconds},
                           {"accounting", w->measured}};
  const SimResult same = simulate(w->traced_threads);
  nlohmann::json check = {{"simulated_seconds", same.seconds},
                          {"measured_seconds", w->measured_wall_seconds},
                          {"time_error", w->measured_wall_seconds > 0
                                             ? same.seconds / w->measured_wall_seconds - 1
                                             : 0.0},
                          {"simulated_lock_wait_seconds", LockSeconds(same.counts.lock_wait, hz)},
                          {"measured_lock_wait_seconds",
                           w->measured.value("lock_wait_seconds", nlohmann::json::object())}};
  nlohmann::json leaves = nlohmann::json::array();
  for (const char* s : kLeavesOut) leaves.push_back(s);
  nlohmann::json result = {
      {"simulated", true},
      {"trace",
       {{"file", a.trace},
        {"scene", w->scene},
        {"variant", w->variant},
        {"threads", w->traced_threads},
        {"queue", w->traced_queue},
        {"lures", w->lures},
        {"scheduler", w->scheduler},
        {"arena", w->arena},
        {"hrad_version", w->hrad_version}}},
      {"variant", w->variant},
      {"queue", w->queue},
      {"model",
       {{"handoff_cycles", machine.handoff_cycles},
        {"handoff", machine.handoff_quantiles.empty() ? "constant"
                                                      : "drawn from the calibration's quantiles"},
        {"calibration", CalibrationJson(cal, a.handoff_cycles >= 0)},
        {"serial_seconds", static_cast<double>(w->serial_cycles) / hz},
        {"section_cycles", w->section_cycles},
        {"tail_cycles", w->tail_cycles},
        {"shots", w->shots.size()},
        {"transfers", base->transfers},
        {"sorted_list_sections_dropped", w->sorted_list_sections_dropped},
        {"leaves_out", leaves}}},
      {"traced_run", traced},
      {"at_traced_threads", check},
      {"configurations", runs}};
  outputs.Write(out, result.dump(1) + "\n");
  outputs.Commit();
  if (!a.quiet) {
    std::fprintf(stderr, "hrad: %s %s (simulated; traced on %d, measured %.3f s, simulated %.3f s):\n",
                 w->scene.c_str(), w->variant.c_str(), w->traced_threads,
                 w->measured_wall_seconds, same.seconds);
    for (const nlohmann::json& j : runs)
      std::fprintf(stderr, "hrad:   P=%-4d %9.3f s  speed-up %6.2f  lock %5.1f %%\n",
                   j["threads"].get<int>(), j["wall_seconds"]["median"].get<double>(),
                   j["speedup_vs_one_thread"].get<double>(),
                   100 * j["cumulated_seconds"]["lock"].get<double>() /
                       std::max(1e-30, j["cumulated_seconds"]["complete"].get<double>()));
  }
  return 0;
}

}  // namespace hrad
