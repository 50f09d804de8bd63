// One test body for every registered variant and every mechanism setting, at 1, 2, 4 and 8
// threads (oversubscribed on small machines): the per-surface radiosity agrees with the
// sequential answer, the mesh is the sequential one (element and link counts), closed
// scenes keep their energy, and no run deadlocks (a watchdog fails the test instead of
// hanging). The same body runs every other scheduler and the library arenas (mimalloc,
// jemalloc) on the small scenes ("Schedulers/...").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <map>
#include <utility>
#include <thread>

#include "scenes/builtin.h"
#include "tests/test_scenes.h"
#include "variants/registry.h"
#include "variants/time_account.h"

namespace hrad {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr bool kThreadSanitizer = true;
#else
constexpr bool kThreadSanitizer = false;
#endif

// Under ThreadSanitizer (10-20x slower) the same runs go at a coarser epsilon; agreement is
// then looser, since the discretisation itself differs by a few percent on the dim faces of
// the Cornell blocks (3.7 % at epsilon 1e-3 and 8 threads; under 1 % at 1e-4).
double Epsilon() { return kThreadSanitizer ? 3e-4 : 1e-4; }
double Agreement() { return kThreadSanitizer ? 0.03 : 0.01; }

struct Mechanisms {
  const char* name;
  bool lazy_copy = true;
  bool lures = true;
  ArenaKind arena = ArenaKind::kThread;
  QueueKind queue = QueueKind::kOptimized;
  bool task_batches = true;  // the transfer level's task manager only
};

const Mechanisms kMechanisms[] = {
    {"default"},
    {"full_copy", false},
    {"no_lures", true, false},
    {"global_arena", true, true, ArenaKind::kGlobal},
    {"system_arena", true, true, ArenaKind::kSystem},
    {"naive_queue", true, true, ArenaKind::kThread, QueueKind::kNaive},
    {"full_copy_no_lures", false, false},
    {"no_batches", true, true, ArenaKind::kThread, QueueKind::kOptimized, false},
};

// Whether variant `v` uses the setting: the element variant locks no receiver across
// transfers, so has no lures (it uses the emitter copies, the arenas and the sorted list,
// variants/element_level.cpp); only the transfer level has a task manager to batch.
bool Uses(const std::string& v, const Mechanisms& m) {
  if (!m.task_batches && v != "transfer") return false;
  return v != "element" || m.lures;
}

// Beside the schedulers: the library arenas.
const Mechanisms kMimalloc = {"mimalloc_arena", true, true, ArenaKind::kMimalloc};
const Mechanisms kJemalloc = {"jemalloc_arena", true, true, ArenaKind::kJemalloc};

struct Case {
  std::string variant;
  Mechanisms mech;
  int threads;
  std::string scheduler = "paper";
  bool small = false;         // the Cornell box and the closed box only,
  bool fixed_office = false;  // and the fixed-mesh office
};

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (const std::string& v : VariantRegistry::Names()) {
    if (v == "sequential") {
      cases.push_back({v, kMechanisms[0], 1});
      continue;
    }
    // The default mechanisms at 1, 2, 4 and 8 threads; each other setting at 2 and at 8
    // (oversubscribed here: where locks, lures and queues are contended most). That keeps
    // every variant's process within about two minutes on two cores.
    for (const Mechanisms& m : kMechanisms) {
      if (!Uses(v, m)) continue;
      for (int t : {1, 2, 4, 8})
        if (&m == &kMechanisms[0] || t == 2 || t == 8) cases.push_back({v, m, t});
    }
  }
  return cases;
}

// Every scheduler but the paper's (above) on every variant it schedules, with and without
// lures; the library arenas under the paper's and the stealing schedulers. Small scenes, and
// the fixed-mesh office (388 surfaces, many shots in flight) for each scheduler at 2 threads.
std::vector<Case> SchedulerCases() {
  std::vector<Case> cases;
  for (const std::string& s : SchedulerNames()) {
    for (const std::string& v : VariantRegistry::Names()) {
      if (v == "sequential" || !SchedulerRefuses(s, v).empty()) continue;
      if (s != "paper") {
        for (const Mechanisms& m : {kMechanisms[0], kMechanisms[2]})
          for (int t : {1, 2, 4})
            if (m.lures || t > 1) cases.push_back({v, m, t, s, true, t == 2 && m.lures});
      }
      if (s == "paper" || s == "stealing")
        for (const Mechanisms& m : {kMimalloc, kJemalloc}) cases.push_back({v, m, 2, s, true});
    }
  }
  return cases;
}

// The sanitizer smoke run (scripts/sanitize): every variant with each mechanism setting it
// uses, at 2 and 4 threads, on the small scenes only. Registered as "Smoke/..."; the normal
// CTest tests leave it out (the All cases cover the same settings on more scenes).
std::vector<Case> SmokeCases() {
  std::vector<Case> cases;
  for (const std::string& v : VariantRegistry::Names()) {
    if (v == "sequential") continue;
    for (const Mechanisms& m : kMechanisms) {
      if (!Uses(v, m)) continue;
      for (int t : {2, 4}) cases.push_back({v, m, t, "paper", true});
    }
  }
  return cases;
}

struct Outcome {
  std::vector<SurfaceResult> surfaces;
  EnergyAccount energy;
  VariantStats stats;
};

// Runs a solve on its own thread; if it does not finish in time the process reports the
// failure and exits (a deadlocked worker cannot be joined).
Outcome RunWithWatchdog(Scene scene, const SolveOptions& so, const std::string& variant,
                        const VariantOptions& vo, const std::string& label) {
  auto future = std::async(std::launch::async, [=] {
    Solver core(scene, so);
    Probe probe;
    Outcome out;
    out.stats = VariantRegistry::Create(variant)->Solve(core, vo, probe);
    out.surfaces = core.SurfaceResults();
    out.energy = core.Energy();
    return out;
  });
  // Generous: a shared 2-core VM under load ran a 13 s CPU solve in 68 s of wall time.
  const auto limit = std::chrono::seconds(kThreadSanitizer ? 900 : 400);
  if (future.wait_for(limit) != std::future_status::ready) {
    std::fprintf(stderr, "watchdog: %s did not finish in %lld s: deadlock or livelock\n",
                 label.c_str(), static_cast<long long>(limit.count()));
    ADD_FAILURE() << "watchdog fired for " << label;
    std::fflush(stderr);
    std::_Exit(1);
  }
  return future.get();
}

// The scenes every case runs: the Cornell box, a closed box with an occluder (energy), and a
// small furnished office (desk with drawers, chair, bookcases, cabinet; many touching faces),
// twice: refined by the oracle ("office"), and on the mesh geometry alone forces
// ("office_fixed_mesh", below).
Scene SceneNamed(const std::string& name) {
  if (name == "cornell") return MakeBuiltinScene("cornell");
  if (name == "office" || name == "office_fixed_mesh") return MakeBuiltinScene("office-room");
  return testing::BoxWithOccluder();
}
SolveOptions OptionsFor(const std::string& name) {
  SolveOptions so;
  so.epsilon = Epsilon();
  // Frozen visibility draws: a link casts the same rays at every shot, so the parallel run
  // and the sequential solve it is held to solve one discrete system in any shooting order.
  // Fresh draws (the default) add the rays' noise between orders: the fixed-mesh office then
  // moves 1-3 % per surface between the emitter variant and the sequential solver. The
  // variants with fresh draws: FreshVisibility below.
  so.fresh_visibility = false;
  if (name == "office") {
    so.epsilon = kThreadSanitizer ? 3e-3 : 1e-3;
    so.convergence = 0.99;
  }
  if (name == "office_fixed_mesh") {
    // Epsilon 1: the oracle refines nothing. Elements split only where geometry forces it
    // (pairs whose samples cannot see each other), and every link after the light's first
    // shot, which opens every order, is a quick link. At order 1 a quick link's visibility
    // is the kernel's alone, so every variant solves the same discrete system, and the
    // order matters only through what is left unshot; hence the high convergence (README,
    // "Does the answer depend on the shooting order?": 0.14 % at most over nine orders). At
    // orders 2 and 3 the rays are weighed by the light of the shot too, which differs with
    // the order: the fixed-mesh office then lands 0.45 % or, in some orders, 1.1-1.55 %
    // off on a bookcase back (emitter at 4 threads, 2026-12-25), no longer one system.
    // The other scenes check the variants at order 2. ThreadSanitizer, with 3 % agreement,
    // stops at 0.9999.
    so.order = 1;
    so.epsilon = 1;
    so.convergence = kThreadSanitizer ? 0.9999 : 0.99999;
  }
  return so;
}

// The refined furnished office is checked surface by surface where the light is: every
// surface carrying at least 1 % of the room's power (area times radiosity) agrees within 2 %,
// and the power-weighted mean deviation is under 0.5 %. Not every surface within 1 %: the
// oracle refines each shot by its own unshot radiosity, so the mesh, and with it the answer
// on small and slit-lit faces, depends on the shooting order, for the sequential solver
// reordered (SolveOptions::order_seed) as much as for the variants (README, "Does the answer
// depend on the shooting order?"). The fixed-mesh office holds every surface to 1 %.
void ExpectOfficeAgrees(const Outcome& got, const Outcome& ref) {
  for (int ch = 0; ch < 3; ++ch) {
    double total = 0, weighted = 0;
    for (const SurfaceResult& r : ref.surfaces) total += r.area * r.radiosity[ch];
    for (size_t i = 0; i < ref.surfaces.size(); ++i) {
      const double want = ref.surfaces[i].radiosity[ch];
      const double have = got.surfaces[i].radiosity[ch];
      weighted += ref.surfaces[i].area * std::fabs(have - want);
      if (ref.surfaces[i].area * want >= 0.01 * total) {
        EXPECT_NEAR(have, want, 0.02 * want)
            << "office " << ref.surfaces[i].name << " channel " << ch;
      }
    }
    EXPECT_LE(weighted, 0.005 * total) << "office channel " << ch;
  }
  // The office's door is open: what is absorbed and left unshot can only fall short of emitted.
  testing::ExpectNoEnergyGained(got.energy, "office");
}

const Outcome& Reference(const std::string& scene_name) {
  static std::map<std::string, Outcome> cache;
  auto it = cache.find(scene_name);
  if (it != cache.end()) return it->second;
  return cache[scene_name] = RunWithWatchdog(SceneNamed(scene_name), OptionsFor(scene_name),
                                             "sequential", VariantOptions{}, "reference");
}

// The sequential solve stopped after exactly `shots` shots. A run in the sequential order
// stops by convergence, and whether the last shot falls before or after the limit is decided
// by float rounding, which the order of parallel sums changes: the element variant on the
// office once stopped at 456 shots against 457, 1.03 % fewer links, the last shot's.
const Outcome& ReferenceAtShots(const std::string& scene_name, int64_t shots) {
  static std::map<std::pair<std::string, int64_t>, Outcome> cache;
  const auto key = std::make_pair(scene_name, shots);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  SolveOptions so = OptionsFor(scene_name);
  so.convergence = 1 - 1e-12;
  so.max_shots = shots;
  return cache[key] =
             RunWithWatchdog(SceneNamed(scene_name), so, "sequential", VariantOptions{}, "reference");
}

// The same work (issue 13): a run that shoots in the sequential order (one worker under the
// paper's scheduler, or the element variant, which parallelises inside each transfer) makes
// the sequential mesh and answer: equal element and link counts. A reordered run refines each
// shot by a different unshot radiosity; its counts are held to the spread that reordering
// the sequential solver alone gives (SolveOptions::order_seed 1-3), widened by what
// concurrent shots add. Measured at 2-8 threads on the 2-core VM: on the office (388
// surfaces) elements stay within 0.1 % of sequential and links within 2.4 %; in the closed
// box (12 surfaces), where up to 8 surfaces shoot at once, each before the others' light
// reaches it, a run takes up to 46 % more, smaller shots and ends up to 12 % coarser, links
// up to 6 % more. The fixed mesh is fixed in any order: elements within 1 %.
bool SameOrder(const Case& c) {
  return c.scheduler == "paper" && (c.threads == 1 || c.variant == "element");
}

struct WorkRange {
  int64_t min_elements, max_elements, min_links, max_links;
};

const WorkRange& OrderSpread(const std::string& scene_name) {
  static std::map<std::string, WorkRange> cache;
  auto it = cache.find(scene_name);
  if (it != cache.end()) return it->second;
  const VariantStats& ref = Reference(scene_name).stats;
  WorkRange range{ref.solve.elements, ref.solve.elements, ref.solve.counters.links,
                  ref.solve.counters.links};
  for (int seed : {1, 2, 3}) {
    SolveOptions so = OptionsFor(scene_name);
    so.order_seed = seed;
    const Outcome o = RunWithWatchdog(SceneNamed(scene_name), so, "sequential", VariantOptions{},
                                      "reference, order seed " + std::to_string(seed));
    range.min_elements = std::min(range.min_elements, o.stats.solve.elements);
    range.max_elements = std::max(range.max_elements, o.stats.solve.elements);
    range.min_links = std::min(range.min_links, o.stats.solve.counters.links);
    range.max_links = std::max(range.max_links, o.stats.solve.counters.links);
  }
  return cache[scene_name] = range;
}

void ExpectSameWork(const Case& c, const std::string& scene_name, const Outcome& got,
                    const Outcome& ref) {
  const double elements = got.stats.solve.elements, links = got.stats.solve.counters.links;
  const double want_elements = ref.stats.solve.elements;
  const double want_links = ref.stats.solve.counters.links;
  const std::string what = scene_name + ", " + std::to_string(got.stats.solve.shooting_iterations) +
                           " shots against " + std::to_string(ref.stats.solve.shooting_iterations);
  if (SameOrder(c)) {
    // The same shots in the same order make the same decisions, whoever runs them and with
    // whatever emitter copy (a lazy copy's children once made the element variant's links
    // depend on which worker had run which transfer: 135,828-136,459 against 136,396).
    EXPECT_EQ(elements, want_elements) << what << ": elements";
    EXPECT_EQ(links, want_links) << what << ": links";
    return;
  }
  if (scene_name == "office_fixed_mesh") {
    EXPECT_NEAR(elements, want_elements, 0.01 * want_elements) << what << ": elements";
    return;
  }
  const WorkRange& r = OrderSpread(scene_name);
  const double element_band = scene_name == "office" ? 0.01 : 0.15, link_band = 0.07;
  EXPECT_GE(elements, r.min_elements - element_band * want_elements) << what << ": elements";
  EXPECT_LE(elements, r.max_elements + element_band * want_elements) << what << ": elements";
  EXPECT_GE(links, r.min_links - link_band * want_links) << what << ": links";
  EXPECT_LE(links, r.max_links + link_band * want_links) << what << ": links";
}

// A run in the sequential order gathers every link as the sequential solver does, each
// receiver subtree by one worker: the same radiosity, to float rounding.
void ExpectSameAnswer(const Outcome& got, const Outcome& ref, const std::string& scene_name) {
  for (int ch = 0; ch < 3; ++ch) {
    double brightest = 0;
    for (const SurfaceResult& r : ref.surfaces) brightest = std::max(brightest, r.radiosity[ch]);
    for (size_t i = 0; i < ref.surfaces.size(); ++i) {
      const double want = ref.surfaces[i].radiosity[ch];
      EXPECT_NEAR(got.surfaces[i].radiosity[ch], want, 1e-9 * want + 1e-15 * brightest)
          << scene_name << " " << ref.surfaces[i].name << " channel " << ch
          << ": not the sequential answer";
    }
  }
}

// Every cycle of threads x wall is in one bucket of the run's time account (within 2 %: the
// buckets are read on the TSC, the wall on the steady clock), and the work shows where it
// was done.
void ExpectTimeAddsUp(const VariantStats& stats, const std::string& label) {
  const TimeAccount a = AccountTime(stats, CyclesPerSecond());
  EXPECT_EQ(a.threads, static_cast<int>(stats.workers.size())) << label;
  EXPECT_LE(std::fabs(a.UnaccountedShare()), 0.02)
      << label << ": accounted " << a.Accounted() << " of " << a.ThreadWallCycles() << " cycles";
  if (stats.solve.shooting_iterations > 0) {
    EXPECT_GT(a.phases[static_cast<int>(Phase::kTransfer)], 0u) << label;
    EXPECT_GT(a.phases[static_cast<int>(Phase::kReceivers)], 0u) << label;
  }
}

class EveryVariant : public ::testing::TestWithParam<Case> {};

TEST_P(EveryVariant, MatchesSequentialKeepsEnergyAndFinishes) {
  const Case& c = GetParam();
  VariantOptions vo;
  vo.threads = c.threads;
  vo.lazy_copy = c.mech.lazy_copy;
  vo.lures = c.mech.lures;
  vo.arena = c.mech.arena;
  vo.queue = c.mech.queue;
  vo.task_batches = c.mech.task_batches;
  vo.scheduler = c.scheduler;
  for (const std::string scene_name : {"cornell", "box", "office", "office_fixed_mesh"}) {
    if (c.small && (scene_name == "office" || (scene_name == "office_fixed_mesh" && !c.fixed_office)))
      continue;
    // ThreadSanitizer runs the offices (its slowest scenes) at two threads only.
    if (scene_name.starts_with("office") && kThreadSanitizer && c.threads != 2) continue;
    // The fixed mesh (the slowest scene, at convergence 0.99999) checks the default
    // mechanisms at every thread count and the other settings at two threads.
    if (scene_name == "office_fixed_mesh" && std::string(c.mech.name) != "default" &&
        c.threads != 2)
      continue;
    const Scene scene = SceneNamed(scene_name);
    const SolveOptions so = OptionsFor(scene_name);
    const Outcome& ref = Reference(scene_name);
    const Outcome got =
        RunWithWatchdog(scene, so, c.variant, vo, c.variant + "/" + c.scheduler + "/" + c.mech.name);
    EXPECT_GE(got.stats.solve.convergence, so.convergence) << scene_name;
    ASSERT_EQ(got.surfaces.size(), ref.surfaces.size());
    const int64_t shots = got.stats.solve.shooting_iterations;
    const Outcome& same_shots = SameOrder(c) && shots != ref.stats.solve.shooting_iterations
                                    ? ReferenceAtShots(scene_name, shots)
                                    : ref;
    ExpectSameWork(c, scene_name, got, same_shots);
    if (SameOrder(c)) ExpectSameAnswer(got, same_shots, scene_name);
    ExpectTimeAddsUp(got.stats, scene_name + " " + c.variant + "/" + c.scheduler);
    if (scene_name == "office") {
      ExpectOfficeAgrees(got, ref);
      continue;
    }
    if (scene_name == "office_fixed_mesh") {
      testing::ExpectFixedMeshAgrees(
          got.surfaces, ref.surfaces, Agreement(),
          [](bool ok, const std::string& name, int ch, double have, double want) {
            EXPECT_TRUE(ok) << "office_fixed_mesh " << name << " channel " << ch << ": " << have
                            << " against " << want;
          });
      testing::ExpectNoEnergyGained(got.energy, "office_fixed_mesh");
      continue;
    }
    // Black channels aside (the Cornell box's coloured walls).
    const double black = 1e-3 * ref.surfaces[0].radiosity[0];
    for (size_t i = 0; i < ref.surfaces.size(); ++i)
      for (int ch = 0; ch < 3; ++ch) {
        const double want = ref.surfaces[i].radiosity[ch];
        if (want <= black) continue;
        EXPECT_NEAR(got.surfaces[i].radiosity[ch], want, Agreement() * want)
            << scene_name << " " << ref.surfaces[i].name << " channel " << ch;
      }
    testing::ExpectNoEnergyGained(got.energy, scene_name);
    if (scene_name == "box") {  // closed: absorbed + unshot = emitted
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(got.energy.absorbed[ch] + got.energy.unshot[ch], got.energy.emitted[ch],
                    0.01 * got.energy.emitted[ch]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, EveryVariant, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return param_info.param.variant + "_" + param_info.param.mech.name +
                                  "_" + std::to_string(param_info.param.threads);
                         });

INSTANTIATE_TEST_SUITE_P(Smoke, EveryVariant, ::testing::ValuesIn(SmokeCases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return param_info.param.variant + "_" + param_info.param.mech.name +
                                  "_" + std::to_string(param_info.param.threads);
                         });

INSTANTIATE_TEST_SUITE_P(Schedulers, EveryVariant, ::testing::ValuesIn(SchedulerCases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return param_info.param.variant + "_" + param_info.param.scheduler +
                                  "_" + param_info.param.mech.name + "_" +
                                  std::to_string(param_info.param.threads);
                         });

// Unsupported combinations are refused by name, before and at the solve.
TEST(SchedulerRegistry, NamesAndRefusals) {
  const std::vector<std::string> names = SchedulerNames();
  for (const char* s : {"paper", "stealing", "tbb", "locality"})
    EXPECT_NE(std::find(names.begin(), names.end(), s), names.end()) << s;
  for (const std::string& v : VariantRegistry::Names()) EXPECT_EQ(SchedulerRefuses("paper", v), "");
  EXPECT_EQ(SchedulerRefuses("stealing", "transfer"), "");
  EXPECT_EQ(SchedulerRefuses("tbb", "transfer"), "");
  EXPECT_EQ(SchedulerRefuses("locality", "emitter"), "");
  EXPECT_NE(SchedulerRefuses("tbb", "emitter").find("it schedules: transfer"), std::string::npos);
  EXPECT_NE(SchedulerRefuses("stealing", "sequential"), "");
  EXPECT_NE(SchedulerRefuses("fifo", "transfer").find("no scheduler 'fifo'"), std::string::npos);
  VariantOptions vo;
  vo.scheduler = "fifo";
  EXPECT_NE(vo.Validate(), "");
  vo.scheduler = "tbb";
  Solver core(MakeBuiltinScene("parallel-plates"), SolveOptions{});
  Probe probe;
  EXPECT_THROW(VariantRegistry::Create("emitter")->Solve(core, vo, probe), std::invalid_argument);
}

// Each scheduler reports its locks, its workers' tasks and their idle time.
TEST(Schedulers, ReportLocksTasksAndIdleTime) {
  SolveOptions so;
  so.epsilon = 1e-3;
  auto lock = [](const Outcome& o, LockClass c) {
    uint64_t n = 0;
    for (const WorkerCounters& w : o.stats.workers) n += w.locks[static_cast<int>(c)].acquisitions;
    return n;
  };
  for (const std::string& s : SchedulerNames()) {
    VariantOptions vo;
    vo.threads = 2;
    vo.scheduler = s;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, "transfer", vo, s);
    ASSERT_EQ(o.stats.workers.size(), 2u) << s;
    EXPECT_EQ(o.stats.scheduler.runtime_concurrency, 2) << s;  // oneTBB's own count for tbb
    uint64_t tasks = 0;
    for (const WorkerCounters& w : o.stats.workers) {
      tasks += w.tasks;
      EXPECT_LE(w.idle_task_cycles, w.stop_cycles - w.start_cycles) << s;
      EXPECT_LE(w.busy_cycles, w.stop_cycles - w.start_cycles) << s;
    }
    EXPECT_GT(tasks, 0u) << s;
    EXPECT_GT(lock(o, LockClass::kReceiver), 0u) << s;
    if (s == "paper" || s == "locality") {
      EXPECT_GT(lock(o, LockClass::kTaskManager), 0u) << s;
    }
    if (s == "stealing") {
      EXPECT_GT(lock(o, LockClass::kTaskDeque), 0u);
    }
    if (s == "stealing" || s == "tbb") {
      EXPECT_GT(lock(o, LockClass::kEmitterSelection), 0u) << s;
      EXPECT_EQ(lock(o, LockClass::kTaskManager), 0u) << s;
    }
  }
}

// Fresh visibility draws hash each link's rays with its emitter's shot count: the element
// variant, which shoots in the sequential order, draws the same rays and makes the same
// answer as the sequential solver, at any thread count.
TEST(FreshVisibility, TheElementVariantDrawsAsTheSequentialSolver) {
  SolveOptions so = OptionsFor("cornell");
  so.fresh_visibility = true;
  const Scene scene = SceneNamed("cornell");
  const Outcome ref = RunWithWatchdog(scene, so, "sequential", VariantOptions{}, "fresh reference");
  VariantOptions vo;
  vo.threads = 4;
  const Outcome got = RunWithWatchdog(scene, so, "element", vo, "element, fresh draws");
  ASSERT_EQ(got.stats.solve.shooting_iterations, ref.stats.solve.shooting_iterations);
  EXPECT_EQ(got.stats.solve.elements, ref.stats.solve.elements);
  EXPECT_EQ(got.stats.solve.counters.links, ref.stats.solve.counters.links);
  ExpectSameAnswer(got, ref, "cornell, fresh draws");
  // And the draws are not the frozen ones: the answer moves.
  const Outcome& frozen = Reference("cornell");
  double moved = 0;
  for (size_t i = 0; i < ref.surfaces.size(); ++i)
    moved = std::max(moved, std::fabs(ref.surfaces[i].radiosity[0] - frozen.surfaces[i].radiosity[0]));
  EXPECT_GT(moved, 0);
}

// Sibling links (SolveOptions::sibling_share) take a link onto a receiver element to its
// children where the receiver is already subdivided. A lure starts as a bare root, so a
// transfer into one asks the receiver's own hierarchy (TransferContext::receiver_source):
// one worker in the sequential order, whose lures are the likely-next-emitter heuristic's,
// then makes the sequential links and answer. Reading only the lure's own structure it did
// not: on cornell at share 0.3, 236,979 links against 247,695.
TEST(SiblingLinks, ALureTakesTheLinksItsReceiverWould) {
  SolveOptions so = OptionsFor("cornell");
  so.sibling_share = 0.3;
  const Scene scene = SceneNamed("cornell");
  const Outcome ref = RunWithWatchdog(scene, so, "sequential", VariantOptions{}, "siblings reference");
  for (const char* variant : {"emitter", "transfer", "element"}) {
    VariantOptions vo;
    vo.threads = std::string(variant) == "element" ? 4 : 1;
    const Outcome got = RunWithWatchdog(scene, so, variant, vo, std::string(variant) + ", siblings");
    SCOPED_TRACE(variant);
    if (std::string(variant) != "element") {
      EXPECT_GT(got.stats.lures.lures, 0);
    }
    ASSERT_EQ(got.stats.solve.shooting_iterations, ref.stats.solve.shooting_iterations);
    EXPECT_EQ(got.stats.solve.elements, ref.stats.solve.elements);
    EXPECT_EQ(got.stats.solve.counters.links, ref.stats.solve.counters.links);
    ExpectSameAnswer(got, ref, std::string("cornell, siblings, ") + variant);
  }
  // Concurrent, a lure reads its receiver's subdivision while another worker extends it
  // (under ThreadSanitizer in the smoke run): it finishes, gains no energy, and does the
  // sequential solve's work to what reordering alone moves it.
  VariantOptions vo;
  vo.threads = 4;
  const Outcome got = RunWithWatchdog(scene, so, "transfer", vo, "transfer, siblings, 4 threads");
  EXPECT_GE(got.stats.solve.convergence, so.convergence);
  testing::ExpectNoEnergyGained(got.energy, "cornell, siblings, transfer at 4 threads");
  EXPECT_GT(got.stats.lures.lures, 0);
  const double links = got.stats.solve.counters.links, want = ref.stats.solve.counters.links;
  std::printf("siblings, transfer at 4 threads: %.0f links against %.0f, %lld lures\n", links, want,
              static_cast<long long>(got.stats.lures.lures));
  EXPECT_NEAR(links, want, 0.1 * want);
}

// With fresh draws (the default) the reordering variants agree with the sequential solve of
// the same draws as a reordered run does with frozen ones: the refined furnished office's
// bright surfaces within 2 %, power-weighted within 0.5 %, the mesh within 2 % (a
// subdivision is 0.5 % of it), and no energy gained.
TEST(FreshVisibility, ReorderingVariantsAgreeWithTheSequentialSolve) {
  SolveOptions so = OptionsFor("office");
  so.fresh_visibility = true;
  const Scene scene = SceneNamed("office");
  const Outcome ref = RunWithWatchdog(scene, so, "sequential", VariantOptions{}, "fresh reference");
  for (const char* variant : {"emitter", "transfer"}) {
    VariantOptions vo;
    vo.threads = 4;
    const Outcome got = RunWithWatchdog(scene, so, variant, vo, std::string(variant) + ", fresh draws");
    SCOPED_TRACE(variant);
    EXPECT_GE(got.stats.solve.convergence, so.convergence);
    EXPECT_NEAR(got.stats.solve.elements, ref.stats.solve.elements, 0.02 * ref.stats.solve.elements);
    ExpectOfficeAgrees(got, ref);
  }
}

TEST(TimeAccount, SplitsThreadsTimesWallIntoItsBuckets) {
  // Two workers over a 1000-cycle run at 1000 cycles per second: set-up until the first
  // start (100), worker 1 starts 50 later, worker 0 stops last (900), then wrap-up.
  VariantStats s;
  s.begin_cycles = 5000;
  s.end_cycles = 6000;
  s.solve.wall_seconds = 1.0;
  s.workers.resize(2);
  s.workers[0].start_cycles = 5100;
  s.workers[0].stop_cycles = 5900;
  s.workers[1].start_cycles = 5150;
  s.workers[1].stop_cycles = 5800;
  s.workers[0].phase_cycles[static_cast<int>(Phase::kTransfer)] = 500;
  s.workers[0].locks[static_cast<int>(LockClass::kReceiver)].wait_cycles = 200;
  s.workers[0].idle_task_cycles = 100;
  s.workers[1].phase_cycles[static_cast<int>(Phase::kPushPull)] = 600;
  s.workers[1].idle_task_cycles = 50;
  const TimeAccount a = AccountTime(s, 1000.0);
  EXPECT_EQ(a.threads, 2);
  EXPECT_EQ(a.setup, 200u);          // 2 x (5100 - 5000)
  EXPECT_EQ(a.startup, 50u);         // worker 1
  EXPECT_EQ(a.final_barrier, 100u);  // worker 1, 5800 -> 5900
  EXPECT_EQ(a.wrap_up, 200u);        // 2 x (6000 - 5900)
  EXPECT_EQ(a.phases[static_cast<int>(Phase::kTransfer)], 500u);
  EXPECT_EQ(a.lock_wait[static_cast<int>(LockClass::kReceiver)], 200u);
  EXPECT_EQ(a.idle_task, 150u);
  EXPECT_EQ(a.Accounted(), 2000u);
  EXPECT_DOUBLE_EQ(a.ThreadWallCycles(), 2000.0);
  EXPECT_DOUBLE_EQ(a.UnaccountedShare(), 0.0);
  s.workers[1].idle_task_cycles = 0;  // 50 cycles of worker 1 in no bucket
  EXPECT_DOUBLE_EQ(AccountTime(s, 1000.0).UnaccountedShare(), 0.025);
}

TEST(TimeAccount, ThePhaseClockChargesEachIntervalOnceAndLeavesWaitsOut) {
  WorkerCounters w;
  w.StartClock(1000);
  w.SwitchPhase(Phase::kTransfer, 1100);                              // 100 of scheduling
  w.locks[static_cast<int>(LockClass::kReceiver)].wait_cycles += 30;  // a wait in the transfer
  const Phase outer = w.SwitchPhase(Phase::kPushPull, 1300);          // 200 - 30 of transfer
  EXPECT_EQ(outer, Phase::kTransfer);
  w.idle_task_cycles += 40;                 // an idle wait in push/pull
  w.SwitchPhase(outer, 1400);               // 100 - 40 of push/pull
  w.SwitchPhase(Phase::kScheduling, 1450);  // 50 more of transfer
  EXPECT_EQ(w.phase_cycles[static_cast<int>(Phase::kScheduling)], 100u);
  EXPECT_EQ(w.phase_cycles[static_cast<int>(Phase::kTransfer)], 220u);
  EXPECT_EQ(w.phase_cycles[static_cast<int>(Phase::kPushPull)], 60u);
  uint64_t sum = w.WaitCycles();
  for (uint64_t p : w.phase_cycles) sum += p;
  EXPECT_EQ(sum, 450u);  // 1000 -> 1450, every cycle once
}

TEST(TimeAccount, EveryVariantAddsUpAndShowsItsPhases) {
  SolveOptions so;
  so.epsilon = 1e-3;
  for (const std::string& v : VariantRegistry::Names()) {
    VariantOptions vo;
    vo.threads = v == "sequential" ? 1 : 2;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, v, vo, v);
    ExpectTimeAddsUp(o.stats, v);
    const TimeAccount a = AccountTime(o.stats, CyclesPerSecond());
    EXPECT_GT(a.phases[static_cast<int>(Phase::kPushPull)], 0u) << v;
    if (v != "sequential") {
      EXPECT_GT(a.setup, 0u) << v;  // the initial shot and the sorted list, before the workers
      EXPECT_GT(a.phases[static_cast<int>(Phase::kCopy)], 0u) << v;  // the emitter copies
    }
  }
}

// The library arenas say what they hold from the system.
TEST(Mechanisms, LibraryArenasReportReservedBytes) {
  SolveOptions so;
  so.epsilon = 1e-3;
  for (ArenaKind a : {ArenaKind::kMimalloc, ArenaKind::kJemalloc}) {
    VariantOptions vo;
    vo.threads = 2;
    vo.arena = a;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, "transfer", vo, ArenaName(a));
    EXPECT_TRUE(o.stats.memory.reserved_known) << ArenaName(a);
    EXPECT_GT(o.stats.memory.bytes_in_use, 0) << ArenaName(a);
    EXPECT_LE(o.stats.memory.bytes_in_use, o.stats.memory.bytes_reserved) << ArenaName(a);
  }
}

// Mechanisms report what they did.
TEST(Mechanisms, AreReportedWhereTheyAct) {
  SolveOptions so;
  so.epsilon = 1e-3;
  VariantOptions vo;
  vo.threads = 4;
  {
    vo.lures = true;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, "transfer", vo, "lures");
    EXPECT_GT(o.stats.lures.lures, 0);
    EXPECT_EQ(o.stats.lures.lures, o.stats.lures.merged_directly + o.stats.lures.merged_pending);
    EXPECT_GT(o.stats.copies.copies, 0);
  }
  {
    vo.lures = false;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, "transfer", vo, "waits");
    EXPECT_EQ(o.stats.lures.lures, 0);
    uint64_t receiver_acquisitions = 0;
    for (const WorkerCounters& w : o.stats.workers)
      receiver_acquisitions += w.locks[static_cast<int>(LockClass::kReceiver)].acquisitions;
    EXPECT_GT(receiver_acquisitions, 0u);
  }
  {
    vo.lures = true;
    vo.arena = ArenaKind::kGlobal;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, "transfer", vo, "global");
    uint64_t allocator = 0;
    for (const WorkerCounters& w : o.stats.workers)
      allocator += w.locks[static_cast<int>(LockClass::kAllocator)].acquisitions;
    EXPECT_GT(allocator, 0u);
    EXPECT_GT(o.stats.memory.bytes_reserved, 0);
    EXPECT_LE(o.stats.memory.bytes_in_use, o.stats.memory.bytes_reserved);
  }
  {
    vo.arena = ArenaKind::kThread;
    vo.queue = QueueKind::kNaive;
    const Outcome o = RunWithWatchdog(MakeBuiltinScene("cornell"), so, "transfer", vo, "naive");
    uint64_t list = 0;
    for (const WorkerCounters& w : o.stats.workers)
      list += w.locks[static_cast<int>(LockClass::kSortedList)].acquisitions;
    EXPECT_GT(list, 0u);
  }
}

}  // namespace
}  // namespace hrad
