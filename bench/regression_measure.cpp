// Running the regression set: see regression_measure.h.
#include "bench/regression_measure.h"

#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>

#include "bench/answer_deviation.h"
#include "bench/calibration.h"
#include "bench/child_process.h"
#include "bench/machine_load.h"
#include "bench/sweep_store.h"
#include "bench/sweep_summary.h"
#include "bench/topology.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The first line a command prints on stdout ("" when it cannot run).
std::string FirstLine(const std::string& command) {
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return "";
  char buf[256] = {};
  std::string line = fgets(buf, sizeof buf, pipe) ? buf : "";
  pclose(pipe);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

std::string Compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

double Sum(const json& rgb) {
  double s = 0;
  for (const json& v : rgb) s += v.get<double>();
  return s;
}

// (absorbed + unshot - emitted) / emitted, summed over channels.
double EnergyGained(const json& result) {
  const json& e = result.at("energy");
  const double emitted = Sum(e.at("emitted"));
  return emitted > 0 ? (Sum(e.at("absorbed")) + Sum(e.at("unshot")) - emitted) / emitted : 0.0;
}

// What one case gathers over its runs.
struct CaseState {
  const RegressionCase* c = nullptr;
  std::string error;
  std::vector<double> wall, solve;
  int under_load = 0;
  json result;  // the first run's, whole (the parallel cases compare answers with it)
  json counters;
  std::vector<std::string> nondeterministic;  // counters that moved between runs
  double worst_energy = -INFINITY, worst_answer = 0, worst_elements = 0;
  std::vector<double> seed_elements;  // kSequential: elements of each order seed's solve
  json instructions;
  std::string instructions_skipped;
};

class Measurer {
 public:
  Measurer(const RegressionCases& cases, const RegressionSetup& setup)
      : cases_(cases), setup_(setup) {
    for (const RegressionCase& c : cases.cases) {
      if (!Selected(c)) continue;
      CaseState s;
      s.c = &c;
      states_.push_back(std::move(s));
    }
  }

  json Run() {
    const int solves =
        static_cast<int>(std::count_if(states_.begin(), states_.end(), [](const CaseState& s) {
          return s.c->kind != CaseKind::kMicro;
        }));
    for (int round = 0; round < cases_.repetitions; ++round) {
      int k = 0;
      for (CaseState& s : states_) {
        if (s.c->kind == CaseKind::kMicro) continue;
        Progress("round %d/%d, %s (%d/%d)", round + 1, cases_.repetitions, s.c->name.c_str(), ++k,
                 solves);
        if (s.error.empty()) TimedRun(s);
        if (round == 0 && s.error.empty()) SeedRuns(s);
      }
    }
    const CachegrindStage stage = MakeCachegrindStage();
    for (size_t i = 0; i < states_.size(); ++i) {
      CaseState& s = states_[i];
      if (!s.error.empty()) continue;
      if (s.c->kind == CaseKind::kSequential && s.c->cachegrind)
        CachegrindRun(s, StagedSolveArgv(stage, *s.c, i));
      if (s.c->kind == CaseKind::kMicro) {
        if (setup_.micro.empty()) {
          s.error = "hrad_micro is not built (the micro suite: HRAD_BUILD_BENCHMARKS)";
          continue;
        }
        CachegrindRun(s, {stage.Place("micro", setup_.micro, /*copy=*/true),
                          "--benchmark_filter=^" + s.c->micro + "(/|$)"});
      }
    }
    json micro_json = nullptr;
    if (!setup_.micro_json.empty() && !setup_.micro.empty()) micro_json = MicroSuite();
    json out = {{"hrad_version", HRAD_VERSION},     {"date", UtcTimestamp()},
                {"cases_file", cases_.source},      {"repetitions", cases_.repetitions},
                {"rules", RulesJson(cases_.rules)}, {"micro_suite", micro_json}};
    const json m = RegressionMachine(setup_);
    out["machine"] = m["machine"];
    out["toolchain"] = m["toolchain"];
    const double calibration = calibration_.empty() ? 0.0 : Median(calibration_);
    out["calibration"] = {{"seconds", calibration_}, {"median", calibration}};
    json cases = json::object();
    for (const CaseState& s : states_) cases[s.c->name] = CaseJson(s, calibration);
    out["cases"] = cases;
    return out;
  }

 private:
  bool Selected(const RegressionCase& c) const {
    if (setup_.only.empty()) return true;
    auto named = [&](const std::string& n) {
      return std::find(setup_.only.begin(), setup_.only.end(), n) != setup_.only.end();
    };
    if (named(c.name)) return true;
    // A selected parallel case needs its sequential case.
    for (const RegressionCase& other : cases_.cases)
      if (other.against == c.name && named(other.name)) return true;
    return false;
  }

  void Progress(const char* fmt, ...) const __attribute__((format(printf, 2, 3))) {
    if (setup_.quiet) return;
    va_list ap;
    va_start(ap, fmt);
    std::fprintf(stderr, "regress: ");
    std::vfprintf(stderr, fmt, ap);
    std::fprintf(stderr, "\n");
    va_end(ap);
  }

  std::string Scratch(const RegressionCase& c, const std::string& suffix) const {
    return (fs::path(setup_.work_dir) / (c.name + "." + suffix)).string();
  }

  std::vector<std::string> SolveArgv(const RegressionCase& c, const std::string& tag) const {
    std::vector<std::string> argv = {setup_.hrad, "solve", c.scene_arg};
    argv.insert(argv.end(), c.solve_args.begin(), c.solve_args.end());
    for (const std::string& a :
         {std::string("--variant"), c.variant, std::string("--threads"), std::to_string(c.threads),
          std::string("--json"), Scratch(c, tag + ".json"), std::string("-q")})
      argv.push_back(a);
    return argv;
  }

  // Where the cachegrind runs find their binaries, scenes and output: a fresh directory whose
  // path has the same length on every machine (/tmp/hrad-cg-XXXXXX), holding copies of the
  // binaries and links to the scenes' folders. The simulated misses depend on where the
  // thread-local blocks and the heap fall within a cache way, and that moved with the length
  // of the binary's own path (the dynamic loader keeps it before them) and of every path a
  // solve keeps: one binary on one input had 1,933,154 D1 misses from /tmp/hrad-cg-bbbbbb/
  // and 2,019,411 (+4.5 %) from /tmp/q/; a clone elsewhere saw +10 % on another case and
  // failed the check. A link is not enough for the binary (the loader sees the target's
  // path). Removed when the run ends.
  struct CachegrindStage {
    std::string dir;  // "" when /tmp is not writable: the real paths are used
    // `target` copied (copy) or linked into the stage as `name`; `target` itself on failure.
    std::string Place(const std::string& name, const std::string& target, bool copy) const {
      if (dir.empty()) return target;
      const fs::path placed = fs::path(dir) / name;
      std::error_code ec;
      fs::remove(placed, ec);
      if (copy)
        fs::copy_file(target, placed, ec);
      else
        fs::create_symlink(target, placed, ec);
      return ec ? target : placed.string();
    }
    ~CachegrindStage() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  };

  static CachegrindStage MakeCachegrindStage() {
    char name[] = "/tmp/hrad-cg-XXXXXX";
    CachegrindStage stage;
    if (mkdtemp(name) == nullptr) return stage;
    struct statvfs fs_info {};
    if (statvfs(name, &fs_info) == 0 && (fs_info.f_flag & ST_NOEXEC) != 0) {
      rmdir(name);  // /tmp mounted noexec: the copies could not run; the real paths are used
      return stage;
    }
    stage.dir = name;
    return stage;
  }

  // The case's solve, as SolveArgv, through the stage: the scene file's folder linked as
  // "s<index>" (an OBJ's MTL and an MGF's includes resolve beside it).
  std::vector<std::string> StagedSolveArgv(const CachegrindStage& stage, const RegressionCase& c,
                                           size_t index) const {
    std::vector<std::string> argv = SolveArgv(c, "cachegrind");
    if (stage.dir.empty()) return argv;
    argv[0] = stage.Place("hrad", setup_.hrad, /*copy=*/true);
    if (fs::path(c.scene_arg).is_absolute()) {  // a file (a built-in's name never is)
      const fs::path file(c.scene_arg);
      const std::string folder =
          stage.Place("s" + std::to_string(index), file.parent_path(), /*copy=*/false);
      if (folder != file.parent_path().string())
        argv[2] = (fs::path(folder) / file.filename()).string();
    }
    for (size_t i = 0; i + 1 < argv.size(); ++i)
      if (argv[i] == "--json") argv[i + 1] = (fs::path(stage.dir) / "out.json").string();
    return argv;
  }

  void TimedRun(CaseState& s) {
    calibration_.push_back(CalibrationSeconds());
    const std::vector<std::string> argv = SolveArgv(*s.c, "run");
    fs::remove(Scratch(*s.c, "run.json"));
    const MachineSample before = SampleMachine();
    const ChildResult r = RunChild(argv, cases_.time_limit_seconds);
    const MachineSample after = SampleMachine();
    if (!r.ok()) {
      s.error = QuotedCommand(argv) + ": " + r.Reason() +
                (r.stderr_tail.empty() ? "" : ": " + r.stderr_tail);
      return;
    }
    const std::optional<json> result = ReadJsonFile(Scratch(*s.c, "run.json"));
    if (!result || !result->contains("stats")) {
      s.error = QuotedCommand(argv) + ": wrote no result JSON";
      return;
    }
    if (LoadBetween(before, after, r.cpu_seconds, r.wall_seconds).under_load) ++s.under_load;
    s.wall.push_back(r.wall_seconds);
    s.solve.push_back(result->at("stats").value("wall_seconds", r.wall_seconds));
    const json counters = WorkCounters(*result);
    if (s.result.is_null()) {
      s.result = *result;
      s.counters = counters;
    } else if (s.c->kind == CaseKind::kSequential) {
      for (const auto& [key, value] : counters.items())
        if (s.counters.value(key, json()) != value &&
            std::find(s.nondeterministic.begin(), s.nondeterministic.end(), key) ==
                s.nondeterministic.end())
          s.nondeterministic.push_back(key);
    }
    if (s.c->kind == CaseKind::kParallel) Invariants(s, *result);
  }

  // The sequential case reordered (its order seeds), once each and untimed: the element
  // counts that a parallel case shooting in another order is held to as well.
  void SeedRuns(CaseState& s) {
    for (int seed : s.c->order_seeds) {
      Progress("%s, order seed %d", s.c->name.c_str(), seed);
      std::vector<std::string> argv = SolveArgv(*s.c, "seed");
      argv.insert(argv.end(), {"--order-seed", std::to_string(seed)});
      fs::remove(Scratch(*s.c, "seed.json"));
      const ChildResult r = RunChild(argv, cases_.time_limit_seconds);
      const std::optional<json> result =
          r.ok() ? ReadJsonFile(Scratch(*s.c, "seed.json")) : std::nullopt;
      if (!result || !result->contains("stats")) {
        s.error = QuotedCommand(argv) + ": " + (r.ok() ? "wrote no result JSON" : r.Reason());
        return;
      }
      s.seed_elements.push_back(result->at("stats").value("elements", 0.0));
    }
  }

  void Invariants(CaseState& s, const json& result) {
    const CaseState* seq = nullptr;
    for (const CaseState& o : states_)
      if (o.c->name == s.c->against) seq = &o;
    if (seq == nullptr || seq->result.is_null()) {
      s.error = "its sequential case '" + s.c->against + "' did not run";
      return;
    }
    // One-sided: a run that shoots further than its sequential case has let more escape an
    // open scene (the Cornell box's front), so it may hold less; it may never hold more.
    s.worst_energy = std::max(s.worst_energy, EnergyGained(result) - EnergyGained(seq->result));
    std::string why;
    const std::optional<AnswerDeviation> d = CompareAnswers(seq->result, result, &why);
    if (!d) {
      s.error = "answers cannot be compared with '" + s.c->against + "': " + why;
      return;
    }
    s.worst_answer = std::max(s.worst_answer, d->power_weighted_mean);
    // Elements: off the sequential count, or off the range its reorderings span (a shot
    // order the variant's concurrency changes moves a 784-element mesh by a subdivision or
    // two, as reordering the sequential solver does).
    s.worst_elements = std::max(
        s.worst_elements, ElementsOffShare(result["stats"].value("elements", 0.0),
                                           seq->result["stats"].value("elements", 0.0),
                                           seq->seed_elements));
  }

  void CachegrindRun(CaseState& s, const std::vector<std::string>& program) {
    if (!setup_.instructions) {
      s.instructions_skipped = "not asked (--no-instructions)";
      return;
    }
    if (!setup_.cachegrind.available) {
      s.instructions_skipped = setup_.cachegrind.why;
      return;
    }
    Progress("%s under cachegrind", s.c->name.c_str());
    const std::string out_file = Scratch(*s.c, "cachegrind.out");
    fs::remove(out_file);
    CachegrindSetup cg = setup_.cachegrind;
    cg.cache_args = kRegressionCacheArgs;
    const std::vector<std::string> argv = CachegrindCommand(cg, out_file, program);
    const ChildResult r = RunChild(argv, 20 * cases_.time_limit_seconds);
    if (!r.ok()) {
      s.error = QuotedCommand(argv) + ": " + r.Reason() +
                (r.stderr_tail.empty() ? "" : ": " + r.stderr_tail);
      return;
    }
    std::string why;
    const std::optional<json> totals = ParseCachegrindOut(out_file, &why);
    if (!totals) {
      s.error = why;
      return;
    }
    s.instructions = {{"instructions", (*totals)["instructions"]},
                      {"d1_misses", (*totals)["d1_misses"]},
                      {"ll_data_misses", (*totals)["ll_data_misses"]},
                      {"seconds", r.wall_seconds}};
  }

  // The native micro suite (its own timing loop) as Google Benchmark JSON, for compare.py.
  json MicroSuite() {
    Progress("micro suite (Google Benchmark JSON for compare.py)");
    const std::vector<std::string> argv = {
        setup_.micro, "--benchmark_filter=^BM_", "--benchmark_min_time=0.05",
        "--benchmark_out=" + setup_.micro_json, "--benchmark_out_format=json"};
    const ChildResult r = RunChild(argv, cases_.time_limit_seconds);
    if (!r.ok()) return {{"error", QuotedCommand(argv) + ": " + r.Reason()}};
    return {{"file", fs::path(setup_.micro_json).filename().string()}, {"seconds", r.wall_seconds}};
  }

  static json RulesJson(const RegressionRules& r) {
    return {{"energy_relative", r.energy_relative},
            {"instruction_threshold", r.instruction_threshold},
            {"miss_threshold", r.miss_threshold},
            {"time_ratio", r.time_ratio},
            {"parallel_energy", r.parallel_energy},
            {"parallel_answer", r.parallel_answer},
            {"parallel_elements", r.parallel_elements}};
  }

  json CaseJson(const CaseState& s, double calibration) const {
    const RegressionCase& c = *s.c;
    static const char* kKinds[] = {"sequential", "parallel", "micro"};
    json j = {{"kind", kKinds[static_cast<int>(c.kind)]}, {"what", c.what}};
    if (c.kind == CaseKind::kMicro) {
      j["benchmark"] = c.micro;
    } else {
      std::vector<std::string> args = {c.scene};
      args.insert(args.end(), c.solve_args.begin(), c.solve_args.end());
      j["solve"] = QuotedCommand(args);
      j["variant"] = c.variant;
      j["threads"] = c.threads;
    }
    if (!s.error.empty()) {
      j["error"] = s.error;
      return j;
    }
    if (c.kind != CaseKind::kMicro) {
      j["counters"] = s.counters;
      j["wall_seconds"] = s.wall;
      j["solve_seconds"] = s.solve;
      j["runs_under_load"] = s.under_load;
      const double wall = Median(s.wall);
      j["normalized_time"] = calibration > 0 ? wall / calibration : 0.0;
    }
    if (c.kind == CaseKind::kSequential) j["nondeterministic"] = s.nondeterministic;
    if (!c.order_seeds.empty())
      j["order_seed_elements"] = {{"seeds", c.order_seeds}, {"elements", s.seed_elements}};
    if (c.kind == CaseKind::kParallel) {
      j["against"] = c.against;
      j["invariants"] = {{"energy_created", s.worst_energy},
                         {"answer_deviation", s.worst_answer},
                         {"elements_share", s.worst_elements}};
      for (const CaseState& o : states_)
        if (o.c->name == c.against && !o.solve.empty())
          j["speedup"] = Median(o.solve) / std::max(Median(s.solve), 1e-9);
    }
    if (!s.instructions.is_null()) j["instructions"] = s.instructions;
    if (!s.instructions_skipped.empty()) j["instructions_skipped"] = s.instructions_skipped;
    return j;
  }

  const RegressionCases& cases_;
  const RegressionSetup& setup_;
  std::vector<CaseState> states_;
  std::vector<double> calibration_;
};

}  // namespace

json RegressionMachine(const RegressionSetup& setup) {
  const json topo = TopologyJson();
  const std::string cls = MachineClass(topo);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  json toolchain = {{"compiler", Compiler()},
                    {"valgrind", setup.cachegrind.available
                                     ? FirstLine("'" + setup.cachegrind.valgrind + "' --version")
                                     : std::string("none")},
                    {"cache_args", kRegressionCacheArgs}};
  return {{"machine", {{"class", cls}, {"host", host}, {"topology", topo}}},
          {"toolchain", toolchain}};
}

json MeasureRegression(const RegressionCases& cases, const RegressionSetup& setup) {
  return Measurer(cases, setup).Run();
}

double ElementsOffShare(double elements, double sequential,
                        const std::vector<double>& seed_elements) {
  double lo = sequential, hi = sequential;
  for (double e : seed_elements) lo = std::min(lo, e), hi = std::max(hi, e);
  const double off = elements < lo ? lo - elements : elements > hi ? elements - hi : 0.0;
  return sequential > 0 ? off / sequential : 0.0;
}

json WorkCounters(const json& result) {
  json c = json::object();
  if (result.contains("scene")) c["surfaces"] = result["scene"].value("surfaces", 0);
  if (const auto it = result.find("stats"); it != result.end())
    for (const char* k : {"elements", "leaves", "links", "near_links", "transfers", "element_pairs",
                          "subdivisions", "visibility_rays", "shooting_iterations"})
      if (it->contains(k)) c[k] = (*it)[k];
  if (const auto it = result.find("energy"); it != result.end())
    for (const char* k : {"emitted", "absorbed", "unshot"})
      if (it->contains(k)) c[std::string("energy_") + k] = (*it)[k];
  return c;
}

}  // namespace hrad
