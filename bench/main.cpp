// The `hrad` command line. User errors (bad scene, bad option, unwritable output) exit with
// status 2 and write nothing; internal failures exit with 1.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "bench/accuracy_command.h"
#include "bench/harness_probe.h"
#include "bench/memory_budget.h"
#include "bench/mesh_export.h"
#include "bench/output_file.h"
#include "bench/papi_counters.h"
#include "bench/result_json.h"
#include "bench/time_account_report.h"
#include "variants/arena.h"
#include "bench/regression_command.h"
#include "bench/simulate_command.h"
#include "bench/stress_command.h"
#include "bench/sweep_command.h"
#include "bench/trace_file.h"
#include "variants/registry.h"
#include "scenes/builtin.h"
#include "scenes/load.h"
#include "solver/render.h"
#include "solver/shooting.h"

namespace hrad {
namespace {

// A user error: exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SolveArgs {
  std::string scene;
  SolveOptions options;
  std::string oracle = "kernel";
  std::string variant = "sequential";
  VariantOptions variant_options;
  std::string lazy_copy = "on", lures = "on", arena = "thread", queue = "optimized", pin = "none";
  std::string scheduler = "paper", batches = "on", visibility_draws = "fresh";
  std::string json_out, ply_out, png_out, trace_out;
  double trace_max_mib = 0;  // 0: a quarter of the machine's memory
  std::string camera;  // "px,py,pz,lx,ly,lz[,fov]"
  int width = 640, height = 480, samples = 2;
  double max_memory_gib = 0;  // 0: kDefaultMemoryShare of the machine's (cgroup's) memory
  bool quiet = false;
  bool verbose = false;
};

// Progress lines on stderr for work that runs over a second.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO)) {}
  ~Progress() { Done(); }
  void Report(const ShootingProgress& p) {
    if (quiet_ || p.seconds < 1.0) return;
    std::lock_guard<std::mutex> lock(mutex_);  // workers report from their threads
    std::fprintf(stderr, "%shrad: %lld shots, convergence %.4f, %lld elements, %.1f s%s",
                 tty_ ? "\r" : "", static_cast<long long>(p.shots), p.convergence,
                 static_cast<long long>(p.elements), p.seconds, tty_ ? "  " : "\n");
    shown_ = true;
  }
  void Done() {
    if (shown_ && tty_) std::fputc('\n', stderr);
    shown_ = false;
  }

 private:
  bool quiet_, tty_, shown_ = false;
  std::mutex mutex_;
};

bool ParseOnOff(const std::string& flag, const std::string& value) {
  if (value == "on") return true;
  if (value == "off") return false;
  throw UsageError(flag + " must be 'on' or 'off', got '" + value + "'");
}

// "px,py,pz,lx,ly,lz[,fov]": position, look-at point, optional vertical field of view.
Camera ParseCamera(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError("--camera: '" + item + "' is not a number");
    }
  }
  if (v.size() != 6 && v.size() != 7)
    throw UsageError("--camera takes px,py,pz,lx,ly,lz[,fov], got " + std::to_string(v.size()) +
                     " numbers");
  for (double x : v)
    if (!std::isfinite(x)) throw UsageError("--camera: numbers must be finite");
  Camera c;
  c.position = {v[0], v[1], v[2]};
  c.look_at = {v[3], v[4], v[5]};
  if (v.size() == 7) c.fov_degrees = v[6];
  if (!(c.fov_degrees > 0 && c.fov_degrees < 180)) throw UsageError("--camera: fov must be in (0, 180)");
  if (Length(c.look_at - c.position) == 0) throw UsageError("--camera: position equals look-at");
  // Up is +y unless the view is vertical.
  const Vec3 dir = Normalize(c.look_at - c.position);
  if (std::abs(dir.y) > 0.99) c.up = {0, 0, 1};
  return c;
}

int RunSolve(SolveArgs a) {
  if (!ParseOracle(a.oracle, &a.options.oracle))
    throw UsageError("--oracle must be 'kernel' or 'power', got '" + a.oracle + "'");
  if (const std::string why = a.options.Validate(); !why.empty()) throw UsageError(why);
  if (a.width < 1 || a.height < 1 || a.width > 16384 || a.height > 16384)
    throw UsageError("--width and --height must be in [1, 16384]");
  if (a.samples < 1 || a.samples > 16) throw UsageError("--samples must be in [1, 16]");
  // The element budget: --max-elements, and what fits in the memory the solve may use.
  if (!(a.max_memory_gib >= 0)) throw UsageError("--max-memory must be >= 0 (GiB; 0: automatic)");
  const uint64_t machine = MemoryLimitBytes();
  const uint64_t memory_budget =
      a.max_memory_gib > 0 ? static_cast<uint64_t>(a.max_memory_gib * (1ULL << 30))
                           : static_cast<uint64_t>(kDefaultMemoryShare * machine);
  const int64_t fits = memory_budget > 0 ? ElementsInBytes(memory_budget, a.options.order) : 0;
  bool memory_bound = false;
  if (fits > 0 && fits < a.options.max_elements) {
    a.options.max_elements = std::max<int64_t>(fits, 1);
    memory_bound = true;
  }

  std::unique_ptr<Variant> variant = VariantRegistry::Create(a.variant);
  if (!variant) {
    std::string names;
    for (const std::string& n : VariantRegistry::Names()) names += (names.empty() ? "" : ", ") + n;
    throw UsageError("no variant '" + a.variant + "' (variants: " + names + ")");
  }
  a.variant_options.lazy_copy = ParseOnOff("--lazy-copy", a.lazy_copy);
  a.variant_options.lures = ParseOnOff("--lures", a.lures);
  a.variant_options.task_batches = ParseOnOff("--batches", a.batches);
  if (!ParseVisibilityDraws(a.visibility_draws, &a.options.fresh_visibility))
    throw UsageError("--visibility-draws must be frozen or fresh, got '" + a.visibility_draws + "'");
  if (!ParseArena(a.arena, &a.variant_options.arena))
    throw UsageError("--arena must be thread, global, system, mimalloc or jemalloc, got '" +
                     a.arena + "'");
  if (const std::string why = ArenaUnavailable(a.variant_options.arena); !why.empty())
    throw UsageError("--arena " + a.arena + ": " + why);
  if (const std::string why = SchedulerRefuses(a.scheduler, a.variant); !why.empty())
    throw UsageError("--scheduler: " + why);
  a.variant_options.scheduler = a.scheduler;
  if (!ParseQueue(a.queue, &a.variant_options.queue))
    throw UsageError("--queue must be naive or optimized, got '" + a.queue + "'");
  PinPolicy pin;
  if (!ParsePin(a.pin, &pin))
    throw UsageError("--pin must be none, compact or scatter, got '" + a.pin + "'");
  if (const std::string why = a.variant_options.Validate(); !why.empty()) throw UsageError(why);
  if (a.variant == "sequential" && a.variant_options.threads != 1)
    throw UsageError("the sequential variant runs on one thread (--threads 1)");
  if (a.variant != "sequential" && a.options.order_seed != 0)
    throw UsageError("--order-seed reorders sequential shooting; variant '" + a.variant +
                     "' schedules its own");
  if (a.options.order_batch < 1)
    throw UsageError("--order-batch must be at least 1, got " + std::to_string(a.options.order_batch));
  if (a.variant != "sequential" && a.options.order_batch != 1)
    throw UsageError("--order-batch batches sequential shots; variant '" + a.variant +
                     "' schedules its own");
  if (a.options.order_batch != 1 && a.options.order_seed != 0)
    throw UsageError("--order-batch and --order-seed are two orders: give one");
  std::optional<Camera> camera_override;
  if (!a.camera.empty()) camera_override = ParseCamera(a.camera);
  Scene scene = LoadScene(a.scene);
  if (!scene.warnings.empty() && !a.quiet) {
    std::string kinds;
    for (const auto& [kind, count] : CountWarnings(scene.warnings))
      kinds += (kinds.empty() ? "" : ", ") + std::to_string(count) + " " + kind;
    std::fprintf(stderr, "hrad: %zu repair warning%s while loading (%s):\n",
                 scene.warnings.size(), scene.warnings.size() == 1 ? "" : "s", kinds.c_str());
    for (size_t i = 0; i < scene.warnings.size() && i < 5; ++i)
      std::fprintf(stderr, "hrad: warning: %s: %s\n", scene.warnings[i].kind.c_str(),
                   scene.warnings[i].message.c_str());
    if (scene.warnings.size() > 5)
      std::fprintf(stderr, "hrad: ... and %zu more (the result JSON's warnings)\n",
                   scene.warnings.size() - 5);
  }
  PendingOutputs outputs;  // reserved before the solve, so a bad path fails fast
  int json_h = -1, ply_h = -1, png_h = -1, trace_h = -1;
  try {
    if (!a.json_out.empty()) json_h = outputs.Reserve(a.json_out);
    if (!a.ply_out.empty()) ply_h = outputs.Reserve(a.ply_out);
    if (!a.png_out.empty()) png_h = outputs.Reserve(a.png_out);
    if (!a.trace_out.empty()) trace_h = outputs.Reserve(a.trace_out);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }

  Solver solver(std::move(scene), a.options);
  Progress progress(a.quiet);
  HarnessProbe probe(a.variant_options.threads, pin,
                     [&](const ShootingProgress& p) { progress.Report(p); });
  // Every worker gets a buffer as it takes its slot; together at most a quarter of the
  // machine's (or cgroup's) memory, or 1 GiB where that is unknown.
  if (!(a.trace_max_mib >= 0)) throw UsageError("--trace-max-mib must be >= 0 (0: automatic)");
  const uint64_t trace_limit =
      a.trace_max_mib > 0 ? static_cast<uint64_t>(a.trace_max_mib * (1 << 20))
                          : (machine > 0 ? machine / 4 : (1ULL << 30));
  if (trace_h >= 0) trace::Start(trace_limit);
  const VariantStats vstats = variant->Solve(solver, a.variant_options, probe);
  const SolveStats& stats = vstats.solve;
  progress.Done();
  nlohmann::json trace_summary = nullptr;
  if (trace_h >= 0) {
    const std::vector<std::unique_ptr<TraceBuffer>> buffers = trace::Stop();
    nlohmann::json run_info = {{"variant", a.variant},
                                     {"threads", a.variant_options.threads},
                                     {"scene", solver.scene().name},
                                     {"patches", solver.scene().patches.size()},
                                     {"cycles_per_second", CyclesPerSecond()},
                                     {"begin_cycles", vstats.begin_cycles},
                                     {"end_cycles", vstats.end_cycles},
                                     {"hrad_version", HRAD_VERSION}};
    // What `hrad simulate` needs to model the run: its mechanisms, and where its wall time
    // went (serial set-up and wrap-up, measured waits by lock class) to validate against.
    const VariantOptions& vo = a.variant_options;
    run_info["options"] = {{"queue", QueueName(vo.queue)},
                           {"lures", vo.lures},
                           {"lazy_copy", vo.lazy_copy},
                           {"arena", ArenaName(vo.arena)},
                           {"scheduler", vo.scheduler},
                           {"task_batches", vo.task_batches},
                           {"task_batch_grain", vo.task_batch_grain}};
    run_info["wall_seconds"] = stats.wall_seconds;
    run_info["accounting"] = TimeAccountJson(AccountTime(vstats, CyclesPerSecond()));
    uint64_t bytes = 0;
    outputs.Write(trace_h, [&](std::ostream& out) { bytes = WriteTrace(out, buffers, run_info); });
    size_t events = 0;
    uint64_t dropped = 0;
    for (const auto& b : buffers) events += b->size(), dropped += b->dropped();
    trace_summary = {{"file", a.trace_out},
                     {"events", events},
                     {"bytes", bytes},
                     {"dropped_events", dropped}};
    if (dropped > 0 && !a.quiet)
      std::fprintf(stderr,
                   "hrad: warning: the trace reached its memory limit (%.0f MiB, "
                   "--trace-max-mib): %llu events dropped, the trace is cut short\n",
                   static_cast<double>(trace_limit) / (1 << 20),
                   static_cast<unsigned long long>(dropped));
  }

  RunInfo run;
  run.variant = a.variant;
  run.options = a.variant_options;
  run.pin = PinName(pin);
  run.pinned = probe.pinned();
  const std::string papi_error = probe.papi_error();
  run.papi = PapiJson(papi_error.empty() ? probe.papi() : std::vector<PapiValues>{}, papi_error);
  if (json_h >= 0) {
    nlohmann::json j = ResultJson(solver, vstats, run);
    j["config"]["max_elements"] = a.options.max_elements;
    j["config"]["memory_budget_bytes"] = memory_budget;
    // Complete: converged to the target with the refinement epsilon asked for. A guard that
    // stopped it is said, and the statistics are those of where it stopped.
    nlohmann::json because = nlohmann::json::array();
    if (stats.stopped_at_max_shots) because.push_back("stopped at --max-shots before convergence");
    if (stats.element_budget_reached) {
      because.push_back(memory_bound ? "memory budget reached: refinement stopped early"
                                     : "element budget (--max-elements) reached: refinement "
                                       "stopped early");
    }
    j["trace"] = trace_summary;
    j["complete"] = because.empty();
    j["incomplete_because"] = because;
    outputs.Write(json_h, j.dump(1) + "\n");
  }
  if (png_h >= 0 || ply_h >= 0) {
    const Camera camera = camera_override.value_or(
        solver.scene().camera.value_or(DefaultCamera(solver.scene())));
    RenderOptions ro;
    ro.width = a.width;
    ro.height = a.height;
    ro.samples = a.samples;
    const Image image = RenderRadiosity(solver, camera, ro);
    const double exposure = AutoExposure(image);
    if (png_h >= 0) outputs.Write(png_h, EncodePng(image.width, image.height, ToneMap(image, exposure)));
    if (ply_h >= 0) outputs.Write(ply_h, EncodePly(solver, exposure));
  }
  outputs.Commit();
  if (!a.quiet)
    std::fprintf(stderr,
                 "hrad: %s: %s x%d: %lld shots to convergence %.4f in %.3f s, %lld elements "
                 "(%lld leaves), %lld rays\n",
                 solver.scene().name.c_str(), a.variant.c_str(), a.variant_options.threads,
                 static_cast<long long>(stats.shooting_iterations),
                 stats.convergence, stats.wall_seconds, static_cast<long long>(stats.elements),
                 static_cast<long long>(stats.leaves),
                 static_cast<long long>(stats.counters.rays));
  if (a.verbose && !a.quiet) PrintTimeAccount(stderr, AccountTime(vstats, CyclesPerSecond()));
  if (stats.stopped_at_max_shots)
    std::fprintf(stderr, "hrad: warning: stopped at --max-shots before the convergence target\n");
  if (stats.element_budget_reached) {
    if (memory_bound) {
      std::fprintf(stderr,
                   "hrad: warning: memory budget reached (%lld elements, %.3g GiB of %s); "
                   "refinement stopped early, accuracy is below what epsilon asks (raise "
                   "--max-memory or --epsilon)\n",
                   static_cast<long long>(a.options.max_elements),
                   static_cast<double>(memory_budget) / (1ULL << 30),
                   a.max_memory_gib > 0 ? "--max-memory" : "half the machine's memory");
    } else {
      std::fprintf(stderr, "hrad: warning: element budget (--max-elements) reached; refinement "
                           "stopped early, accuracy is below what epsilon asks\n");
    }
  }
  return 0;
}

int RunScenes() {
  for (const BuiltinScene& s : BuiltinScenes()) {
    std::printf("%-22s %s%s%s\n", s.name.c_str(), s.hard_case ? "[hard case] " : "",
                static_cast<bool>(s.exact) ? "[exact answers] " : "", s.description.c_str());
    for (const SceneParameter& p : s.parameters)
      std::printf("    %-18s %s (default %s)\n", p.name.c_str(), p.description.c_str(),
                  p.default_value.c_str());
  }
  std::printf("\nUse NAME or NAME:key=value,key=value wherever a scene file is accepted.\n");
  return 0;
}

[[gnu::noinline]] int Main(int argc, char** argv) {
  CLI::App app{"hrad: parallel hierarchical wavelet radiosity, benchmark and profiling harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", HRAD_VERSION);

  SolveArgs solve;
  bool no_cull = false;
  CLI::App* cmd_solve = app.add_subcommand("solve", "Solve one scene and write its results");
  cmd_solve->add_option("scene", solve.scene, "Scene file (.json) or built-in name[:params]")
      ->required();
  cmd_solve->add_option("--order", solve.options.order, "Basis order: 1, 2 or 3")
      ->capture_default_str();
  cmd_solve->add_option("--epsilon", solve.options.epsilon,
                        "Refinement tolerance, relative to the emitted power")
      ->capture_default_str();
  cmd_solve->add_option("--min-area", solve.options.min_area,
                        "Smallest element, relative to the total area")
      ->capture_default_str();
  cmd_solve->add_option("--convergence", solve.options.convergence,
                        "Stop at 1 - unshot/initial unshot")
      ->capture_default_str();
  cmd_solve->add_option("--oracle", solve.oracle, "Refinement oracle: kernel or power")
      ->capture_default_str();
  cmd_solve->add_option("--variant", solve.variant,
                        "Parallel variant: sequential, emitter, transfer, element")
      ->capture_default_str();
  cmd_solve->add_option("--threads", solve.variant_options.threads, "Worker threads")
      ->capture_default_str();
  cmd_solve->add_option("--lazy-copy", solve.lazy_copy, "Lazy emitter copies: on or off")
      ->capture_default_str();
  cmd_solve->add_option("--lures", solve.lures, "Lures for locked receivers: on or off")
      ->capture_default_str();
  cmd_solve->add_option("--arena", solve.arena,
                        "Element allocator: thread, global, system, mimalloc or jemalloc")
      ->capture_default_str();
  cmd_solve->add_option("--scheduler", solve.scheduler,
                        "Emitter choice and transfer order: paper, locality, stealing, tbb")
      ->capture_default_str();
  cmd_solve->add_option("--queue", solve.queue, "Sorted-list management: naive or optimized")
      ->capture_default_str();
  cmd_solve->add_option("--batches", solve.batches,
                        "Transfer level's task manager hands out runs of small transfers, "
                        "sized by measured cost: on or off (one per request, the paper's)")
      ->capture_default_str();
  cmd_solve->add_option("--batch-grain", solve.variant_options.task_batch_grain,
                        "With batches: how many times a visit's measured cost the transfers "
                        "it takes must cost, in [1, 1e6]")
      ->capture_default_str();
  cmd_solve->add_option("--pin", solve.pin, "Thread pinning: none, compact or scatter")
      ->capture_default_str();
  cmd_solve->add_option("--receiver-detail", solve.options.receiver_detail,
                        "Take a link onto an already subdivided receiver to its children when it "
                        "would misplace more than this share of what it carries (0: off; 0.03 "
                        "keeps a furnace's leaves within 1 % at order 2; README, accuracy)")
      ->capture_default_str();
  cmd_solve->add_option("--sibling-share", solve.options.sibling_share,
                        "Take a link onto an already subdivided receiver to its children when it "
                        "and the links its emitter's split made with it would misplace more than "
                        "this share of the threshold (0: off; default -1: 0.3 at order 1, which "
                        "makes order 1 converge, off at orders 2 and 3; README, accuracy)")
      ->capture_default_str();
  cmd_solve->add_option("--visibility-draws", solve.visibility_draws,
                        "A link's jittered visibility rays: fresh (drawn again at each shot of "
                        "an emitter, so few-ray errors average out; README, energy balance) or "
                        "frozen (the same at every shot; a fixed mesh is then one discrete "
                        "system in any shooting order)")
      ->capture_default_str();
  cmd_solve->add_option("--visibility-seed", solve.options.visibility_seed,
                        "Which draw of the jittered visibility and culling rays: 0 the default; "
                        "solving with a few seeds shows how much of an answer is the rays' noise "
                        "(README, how noisy is an answer)")
      ->capture_default_str();
  cmd_solve->add_flag("--force-effects", solve.options.force_all_effects,
                      "Simulate every effect even where it cannot change the answer");
  cmd_solve->add_flag("--no-cull", no_cull,
                      "Transfer to every facing receiver (no culling of unseen ones)");
  cmd_solve->add_option("--order-seed", solve.options.order_seed,
                        "Sequential only: 0 shoots the largest unshot power first (the paper); "
                        "N draws each shot, from seed N, among the surfaces with at least half "
                        "the largest unshot power")
      ->capture_default_str();
  cmd_solve->add_option("--order-batch", solve.options.order_batch,
                        "Sequential only: shoot up to N surfaces at once (the largest unshot "
                        "power first, each with at least half of it), each from a snapshot "
                        "taken before any of them shoots: what N idle workers do")
      ->capture_default_str();
  cmd_solve->add_option("--max-elements", solve.options.max_elements, "Element budget")
      ->capture_default_str();
  cmd_solve->add_option("--max-shots", solve.options.max_shots, "Shooting iterations budget")
      ->capture_default_str();
  cmd_solve->add_option("--max-memory", solve.max_memory_gib,
                        "GiB the mesh may take (0: half the machine's or cgroup's memory); "
                        "refinement stops there, reported");
  cmd_solve->add_option("--json", solve.json_out, "Write the result JSON here");
  cmd_solve->add_option("--ply", solve.ply_out, "Write the leaf mesh (PLY, vertex colours)");
  cmd_solve->add_option("--trace", solve.trace_out,
                        "Write the run's task trace: phases, locks, transfers, shots of every "
                        "worker on the TSC (README \"Traces\")");
  cmd_solve->add_option("--trace-max-mib", solve.trace_max_mib,
                        "MiB the trace's buffers may take (0: a quarter of the machine's "
                        "memory); events past it are counted as dropped");
  cmd_solve->add_option("--png", solve.png_out, "Render the solution to a PNG");
  cmd_solve->add_option("--camera", solve.camera,
                        "PNG view px,py,pz,lx,ly,lz[,fov]: position, look-at, vertical fov");
  cmd_solve->add_option("--width", solve.width, "PNG width")->capture_default_str();
  cmd_solve->add_option("--height", solve.height, "PNG height")->capture_default_str();
  cmd_solve->add_option("--samples", solve.samples, "PNG samples per pixel and axis")
      ->capture_default_str();
  cmd_solve->add_flag("-q,--quiet", solve.quiet, "No progress or summary on stderr");
  cmd_solve->add_flag("-v,--verbose", solve.verbose,
                      "After the summary, where the time went (threads x wall, by phase)");

  app.add_subcommand("scenes", "List the built-in scenes and their parameters");
  SweepArgs sweep;
  CLI::App* cmd_sweep = AddSweepCommand(app, &sweep);
  SweepTaskArgs sweep_task;
  CLI::App* cmd_sweep_task = AddSweepTaskCommand(app, &sweep_task);

  RegressArgs regress;
  CLI::App* cmd_regress = AddRegressCommand(app, &regress);

  StressArgs stress;
  CLI::App* cmd_stress = AddStressCommand(app, &stress);

  SimulateArgs simulate;
  CLI::App* cmd_simulate = AddSimulateCommand(app, &simulate);
  AccuracyArgs accuracy;
  CLI::App* cmd_accuracy = app.add_subcommand(
      "accuracy", "Error against the exact answer or a converged reference, versus time, over "
                  "orders and epsilons");
  cmd_accuracy->add_option("scene", accuracy.scene, "Scene file or built-in name[:params]")
      ->required();
  cmd_accuracy->add_option("--orders", accuracy.orders, "Orders, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd_accuracy->add_option("--epsilons", accuracy.epsilons, "Epsilons, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd_accuracy->add_option("--out", accuracy.out, "Directory for accuracy.json")->required();
  cmd_accuracy->add_option("--convergence", accuracy.convergence, "Convergence of every solve")
      ->capture_default_str();
  cmd_accuracy->add_option("--min-area", accuracy.min_area,
                           "Smallest element, relative to the total area")
      ->capture_default_str();
  cmd_accuracy->add_option("--receiver-detail", accuracy.receiver_detail,
                           "The measured solves' --receiver-detail (not the reference's)")
      ->capture_default_str();
  cmd_accuracy->add_option("--sibling-share", accuracy.sibling_share,
                           "The measured solves' --sibling-share (not the reference's; default "
                           "-1: by the order, as hrad solve's)")
      ->capture_default_str();
  cmd_accuracy->add_option("--visibility-draws", accuracy.visibility_draws,
                           "Every solve's visibility draws, the reference's too: frozen or fresh "
                           "(as hrad solve's)")
      ->capture_default_str();
  cmd_accuracy->add_option("--repetitions", accuracy.repetitions,
                           "Timed solves per point (interleaved; the median is reported)")
      ->capture_default_str();
  cmd_accuracy->add_option("--visibility-seeds", accuracy.visibility_seeds,
                           "Solve each point with this many draws of the rays (visibility seeds "
                           "0 .. N-1; seed 0 timed): the error's spread over them, the rays' "
                           "noise, in error_over_seeds")
      ->capture_default_str();
  cmd_accuracy->add_option("--reference-order", accuracy.reference_order,
                           "Order of the converged reference (scenes without exact answers)")
      ->capture_default_str();
  cmd_accuracy->add_option("--reference-epsilon", accuracy.reference_epsilon,
                           "Epsilon of the reference (default: a quarter of the smallest)");
  cmd_accuracy->add_option("--samples-per-side", accuracy.samples_per_side,
                           "Sample points per patch side for the pointwise error")
      ->capture_default_str();
  cmd_accuracy->add_flag("-q,--quiet", accuracy.quiet, "No progress on stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    solve.options.cull = !no_cull;
    if (cmd_solve->parsed()) return RunSolve(solve);
    if (cmd_accuracy->parsed()) return RunAccuracy(accuracy);
    if (cmd_sweep->parsed()) return RunSweepCommand(sweep);
    if (cmd_sweep_task->parsed()) return RunSweepTaskCommand(sweep_task);
    if (cmd_regress->parsed()) return RunRegressCommand(regress);
    if (cmd_stress->parsed()) return RunStressCommand(stress);
    if (cmd_simulate->parsed()) return RunSimulateCommand(simulate);
    return RunScenes();
  } catch (const SceneError& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hrad: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hrad: error: out of memory (lower --max-elements or raise --epsilon)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrad: internal error: %s\n", e.what());
    return 1;
  }
}

}  // namespace
}  // namespace hrad

// The main thread's stack begins below argv and the environment, so where its frames fall
// within a cache way moved with their length: the checkout's path, the user's variables. A
// solve's scratch on that stack then shared cache sets with different heap arrays, and the
// simulated D1 misses of one binary on one input moved by 7 % with 2 KB of environment (and
// by 10 % between this VM and CI, past the regression check's threshold). Padding the stack to
// a fixed offset within 64 KiB (the simulated last level's set period; a multiple of every
// L1's) takes that out, and the same for the native timings' alignment effects (Mytkowicz et
// al., "Producing wrong data without doing anything obviously wrong!", ASPLOS 2009).
int main(int argc, char** argv) {
  constexpr uintptr_t kPeriod = 64 * 1024;
  char here;
  const uintptr_t offset = reinterpret_cast<uintptr_t>(&here) % kPeriod;
  char* pad = static_cast<char*>(__builtin_alloca(offset + 1));
  asm volatile("" : : "r"(pad) : "memory");  // keep the pad
  return hrad::Main(argc, argv);
}
