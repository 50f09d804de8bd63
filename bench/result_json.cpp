// Result JSON assembly.
#include "bench/result_json.h"

#include <sys/resource.h>

#include <cstdio>

#include "bench/time_account_report.h"
#include "bench/topology.h"

namespace hrad {
namespace {

nlohmann::json RgbJson(const Rgb& c) { return nlohmann::json::array({c[0], c[1], c[2]}); }

}  // namespace

// The address space's high-water mark (VmHWM), which exec resets. getrusage's ru_maxrss is
// not: a child of a large parent (a sweep that has read a 100 MB run JSON) reports the
// parent's size at fork as its own peak. ru_maxrss only where /proc is not there.
int64_t PeakRssBytes() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    long long kib = -1;
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %lld kB", &kib) == 1) break;
    std::fclose(f);
    if (kib >= 0) return static_cast<int64_t>(kib) * 1024;
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<int64_t>(u.ru_maxrss) * 1024;
}

nlohmann::json LocksJson(const std::vector<WorkerCounters>& workers) {
  nlohmann::json locks = nlohmann::json::array();
  for (int k = 0; k < kLockClasses; ++k) {
    LockCounters sum;
    for (const WorkerCounters& w : workers) sum += w.locks[k];
    locks.push_back({{"class", LockClassName(static_cast<LockClass>(k))},
                     {"acquisitions", sum.acquisitions},
                     {"contended", sum.contended},
                     {"wait_cycles", sum.wait_cycles},
                     {"hold_cycles", sum.hold_cycles}});
  }
  return locks;
}

nlohmann::json ResultJson(const Solver& solver, const VariantStats& vstats, const RunInfo& run) {
  const SolveStats& stats = vstats.solve;
  const Scene& scene = solver.scene();
  const SolveOptions& o = solver.options();
  nlohmann::json j;
  j["hrad_version"] = HRAD_VERSION;
  j["scene"] = {{"name", scene.name},
                {"surfaces", scene.surfaces.size()},
                {"patches", scene.patches.size()},
                {"emitters", scene.EmitterCount()},
                {"point_lights", scene.point_lights.size()},
                {"area", scene.TotalArea()}};
  // Repairs made while loading (the first 100 messages; the count is complete).
  nlohmann::json messages = nlohmann::json::array();
  for (size_t i = 0; i < scene.warnings.size() && i < 100; ++i) {
    messages.push_back({{"kind", scene.warnings[i].kind}, {"message", scene.warnings[i].message}});
  }
  j["warnings"] = {{"count", scene.warnings.size()},
                   {"by_kind", CountWarnings(scene.warnings)},
                   {"messages", messages}};
  j["config"] = {{"variant", run.variant},
                 {"threads", run.options.threads},
                 {"lazy_copy", run.options.lazy_copy},
                 {"lures", run.options.lures},
                 {"arena", ArenaName(run.options.arena)},
                 {"queue", QueueName(run.options.queue)},
                 {"scheduler", run.options.scheduler},
                 {"task_batches", run.options.task_batches},
                 {"task_batch_grain", run.options.task_batch_grain},
                 {"pin", run.pin},
                 {"order", o.order},
                 {"epsilon", o.epsilon},
                 {"min_area", o.min_area},
                 {"convergence_target", o.convergence},
                 {"oracle", OracleName(o.oracle)},
                 {"force_all_effects", o.force_all_effects},
                 {"receiver_detail", o.receiver_detail},
                 {"sibling_share", o.SiblingShare()},
                 {"visibility_draws", VisibilityDrawsName(o.fresh_visibility)},
                 {"visibility_seed", o.visibility_seed},
                 {"cull", o.cull},
                 {"order_seed", o.order_seed},
                 {"order_batch", o.order_batch}};
  const TransferCounters& c = stats.counters;
  j["stats"] = {{"wall_seconds", stats.wall_seconds},
                {"convergence", stats.convergence},
                {"shooting_iterations", stats.shooting_iterations},
                {"transfers", c.transfers},
                {"element_pairs", c.element_pairs},
                {"links", c.links},
                {"near_links", c.near_links},
                {"quick_links", c.quick_links},
                {"elements", stats.elements},
                {"leaves", stats.leaves},
                {"visibility_rays", c.rays},
                {"subdivisions", c.subdivisions},
                {"culled_receivers", c.culled},
                {"cull_rays", c.cull_rays},
                {"initial_unshot_power", stats.initial_unshot},
                {"stopped_at_max_shots", stats.stopped_at_max_shots},
                {"element_budget_reached", stats.element_budget_reached}};
  const Effects& fx = solver.effects();
  j["effects"] = {{"visibility", fx.visibility},
                  {"direct_light", fx.direct_light},
                  {"interreflection", fx.interreflection}};
  // Absorbed power is complete only if no receiver was skipped for being black.
  bool complete = o.force_all_effects;
  if (!complete) {
    complete = true;
    for (int i = 0; i < solver.patch_count(); ++i)
      if (MaxComponent(solver.reflectance(i)) <= 0) complete = false;
  }
  const EnergyAccount e = solver.Energy();
  j["energy"] = {{"emitted", RgbJson(e.emitted)},
                 {"absorbed", RgbJson(e.absorbed)},
                 {"unshot", RgbJson(e.unshot)},
                 {"overdelivered", RgbJson(e.overdelivered)},
                 {"debts", e.debts},
                 {"owed", RgbJson(e.owed)},
                 {"absorbed_complete", complete}};
  nlohmann::json surfaces = nlohmann::json::array();
  for (const SurfaceResult& s : solver.SurfaceResults())
    surfaces.push_back({{"name", s.name},
                        {"area", s.area},
                        {"radiosity", RgbJson(s.radiosity)},
                        {"unshot", RgbJson(s.unshot)},
                        {"elements", s.elements},
                        {"leaves", s.leaves}});
  j["surfaces"] = surfaces;
  j["locks"] = LocksJson(vstats.workers);
  const double hz = CyclesPerSecond();
  nlohmann::json threads = nlohmann::json::array();
  for (size_t i = 0; i < vstats.workers.size(); ++i) {
    const WorkerCounters& w = vstats.workers[i];
    uint64_t wait = 0;
    for (const LockCounters& l : w.locks) wait += l.wait_cycles;
    nlohmann::json phases = nlohmann::json::object();
    for (int k = 0; k < kPhases; ++k) phases[PhaseName(static_cast<Phase>(k))] = w.phase_cycles[k];
    threads.push_back({{"worker", i},
                       {"busy_cycles", w.busy_cycles},
                       {"phase_cycles", phases},
                       {"idle_task_cycles", w.idle_task_cycles},
                       {"idle_barrier_cycles", w.idle_barrier_cycles},
                       {"lock_wait_cycles", wait},
                       {"tasks", w.tasks},
                       {"steals", w.steals},
                       {"pu", i < run.pinned.size() ? run.pinned[i] : -1}});
  }
  j["threads"] = threads;
  j["accounting"] = TimeAccountJson(AccountTime(vstats, hz));
  {
    uint64_t tasks = 0, steals = 0, idle = 0;
    int ran = 0;
    for (const WorkerCounters& w : vstats.workers) {
      tasks += w.tasks;
      steals += w.steals;
      idle += w.idle_task_cycles + w.idle_barrier_cycles;
      ran += w.tasks > 0;
    }
    j["scheduler"] = {{"name", run.options.scheduler},
                      {"runtime_concurrency", vstats.scheduler.runtime_concurrency},
                      {"workers_with_tasks", ran},
                      {"tasks", tasks},
                      {"steals", steals},
                      {"deferred", vstats.scheduler.deferred},
                      {"idle_cycles", idle}};
  }
  j["cycles_per_second"] = hz;
  j["lures"] = {{"lures", vstats.lures.lures},
                {"merged_directly", vstats.lures.merged_directly},
                {"merged_pending", vstats.lures.merged_pending},
                {"likely_next_emitter", vstats.lures.heuristic}};
  j["copies"] = {{"copies", vstats.copies.copies},
                 {"elements_copied", vstats.copies.elements_copied},
                 {"elements_pushed", vstats.copies.elements_pushed}};
  const MemoryStats& m = vstats.memory;
  // Reserved is unknown where an allocator library cannot tell: null, and said so.
  const nlohmann::json reserved = m.reserved_known ? nlohmann::json(m.bytes_reserved) : nlohmann::json();
  const nlohmann::json utilisation =
      !m.reserved_known ? nlohmann::json()
      : nlohmann::json(m.bytes_reserved > 0 ? static_cast<double>(m.bytes_in_use) / m.bytes_reserved : 0.0);
  j["memory"] = {{"element_bytes_in_use", m.bytes_in_use},
                 {"element_bytes_reserved", reserved},
                 {"reserved_available", m.reserved_known},
                 {"utilisation", utilisation},
                 {"arena", ArenaName(run.options.arena)},
                 {"peak_rss_bytes", PeakRssBytes()}};
  j["papi"] = run.papi;
  j["topology"] = TopologyJson();
  return j;
}

}  // namespace hrad
