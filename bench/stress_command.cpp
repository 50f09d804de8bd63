// Randomized stress: draws, child solves under a watchdog, checks, and the command of every
// failure.
#include "bench/stress_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "bench/child_process.h"
#include "bench/output_file.h"
#include "variants/registry.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;

// One random solve: what runs, and how it is checked.
struct Draw {
  std::string scene;
  int order = 1;
  // Epsilon 1: the mesh is the geometry's and the answer comparable; converged far enough
  // (0.99999, as the variants test) that the shooting order no longer moves dim faces (at
  // 0.999 a Cornell block face moves 3.5 % with the order of 9 threads).
  bool fixed_mesh = true;
  double epsilon = 1;
  double convergence = 0.99999;
  std::string variant, arena, queue, scheduler;
  int threads = 2;
  bool lazy_copy = true, lures = true;
  bool batches = true;  // transfer level's task manager (drawn last: earlier draws unchanged)
};

template <typename T>
const T& Pick(std::mt19937_64& rng, const std::vector<T>& from) {
  return from[std::uniform_int_distribution<size_t>(0, from.size() - 1)(rng)];
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// Small generated scenes, each with random parameters: closed and open, shadowed, touching,
// slivers, many emitters, scales from 1e-3 to 1e3, furniture.
std::string RandomScene(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 10);
  const std::vector<double> scales{1e-3, 1, 1e3};
  const std::vector<double> reflectances{0.3, 0.5, 0.8, 0.95};
  switch (kind(rng)) {
    case 0: return "cornell";
    case 1:
      return "furnace:reflectance=" + Num(Pick(rng, reflectances)) +
             ",length=" + Num(Pick(rng, std::vector<double>{1, 2, 3}));
    case 2:
      return "occluded-plates:occluder=" +
             Pick(rng, std::vector<std::string>{"centred", "offset", "strip", "pair", "tilted",
                                                "touching"}) +
             ",scale=" + Num(Pick(rng, scales));
    case 3:
      return "touching-boxes:reflectance=" + Num(Pick(rng, reflectances)) +
             ",scale=" + Num(Pick(rng, scales));
    case 4: return "coplanar-overlap:scale=" + Num(Pick(rng, scales));
    case 5:
      return "slivers:aspect=" + Num(Pick(rng, std::vector<double>{1e2, 1e4})) +
             ",scale=" + Num(Pick(rng, scales));
    case 6: return "tiny-emitters:n=" + Num(Pick(rng, std::vector<double>{4, 8, 16}));
    case 7: return "hairline";
    case 8: return "furnished-box";
    case 9: return "office-room";
    default:
      return "office-floor:rooms=1,seed=" + std::to_string(rng() % 1000) +
             ",furnished=" + Pick(rng, std::vector<std::string>{"0", "1"}) + ",clutter=0.2";
  }
}

Draw MakeDraw(uint64_t seed, int run) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(run)};
  std::mt19937_64 rng(seq);
  Draw d;
  d.scene = RandomScene(rng);
  d.order = Pick(rng, std::vector<int>{1, 1, 2, 2, 3});
  // The office floor's 5,000 surfaces take thousands of shots to 0.99999: refined only.
  d.fixed_mesh = std::uniform_real_distribution<double>(0, 1)(rng) < 0.6 &&
                 d.scene.rfind("office-floor", 0) != 0;
  if (!d.fixed_mesh) {
    d.epsilon = Pick(rng, std::vector<double>{1e-2, 3e-3, 1e-3});
    d.convergence = Pick(rng, std::vector<double>{0.9, 0.99});
  }
  d.variant = Pick(rng, std::vector<std::string>{"emitter", "transfer", "element"});
  d.threads = std::uniform_int_distribution<int>(2, 16)(rng);
  d.arena = Pick(rng, std::vector<std::string>{"thread", "global", "system", "mimalloc", "jemalloc"});
  if (d.variant != "element") {  // the element variant copies no emitter and locks no receiver
    d.lazy_copy = rng() % 2;
    d.lures = rng() % 2;
    d.queue = Pick(rng, std::vector<std::string>{"naive", "optimized"});
  }
  std::vector<std::string> schedulers;
  for (const std::string& s : SchedulerNames())
    if (SchedulerRefuses(s, d.variant).empty()) schedulers.push_back(s);
  d.scheduler = schedulers.empty() ? "paper" : Pick(rng, schedulers);
  if (d.variant == "transfer") d.batches = rng() % 2;
  return d;
}

// The child solve of draw `d`: its parallel run, or (`sequential`) the sequential solve of
// the same settings, reordered by `order_seed` when it is not 0 or batched by `order_batch`
// when it is not 1.
std::vector<std::string> SolveArgv(const std::string& hrad, const Draw& d, bool sequential,
                                   const std::string& json, int order_seed = 0,
                                   int order_batch = 1) {
  std::vector<std::string> argv{hrad,          "solve",         d.scene,
                                "--order",     std::to_string(d.order),
                                "--epsilon",   Num(d.epsilon),  "--convergence",
                                Num(d.convergence)};
  if (!sequential) {
    argv.insert(argv.end(), {"--variant", d.variant, "--threads", std::to_string(d.threads),
                             "--arena", d.arena, "--scheduler", d.scheduler});
    if (d.variant != "element") {
      argv.insert(argv.end(), {"--lazy-copy", d.lazy_copy ? "on" : "off", "--lures",
                               d.lures ? "on" : "off", "--queue", d.queue});
    }
    if (!d.batches) argv.insert(argv.end(), {"--batches", "off"});
  }
  // On the fixed mesh the run is held to the sequential discrete system, which frozen draws
  // keep one in every shooting order; fresh ones (the default) would add the rays' noise
  // between orders (README, "Exact answers, hard cases, energy balance").
  if (d.fixed_mesh) argv.insert(argv.end(), {"--visibility-draws", "frozen"});
  if (sequential && order_seed != 0) {
    argv.insert(argv.end(), {"--order-seed", std::to_string(order_seed)});
  }
  if (sequential && order_batch != 1) {
    argv.insert(argv.end(), {"--order-batch", std::to_string(order_batch)});
  }
  argv.insert(argv.end(), {"--json", json, "-q"});
  return argv;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The most energy a solve created: max over channels of (absorbed + unshot) / emitted - 1
// (negative in open scenes, which lose light). 0 when nothing is emitted.
double EnergyGain(const nlohmann::json& result) {
  const auto& e = result["energy"];
  double gain = -INFINITY;
  for (int c = 0; c < 3; ++c) {
    const double emitted = e["emitted"][c], absorbed = e["absorbed"][c], unshot = e["unshot"][c];
    if (emitted > 0) gain = std::fmax(gain, (absorbed + unshot) / emitted - 1);
  }
  return std::isfinite(gain) ? gain : 0;
}

// No solve may create energy: absorbed + unshot <= emitted (1 + 1e-4). The core's
// conservation account (Solver::SettleShot) holds every shot of every variant to it, in any
// order, so a gain is a failure whatever the sequential solve does.
constexpr double kGainLimit = 1e-4;

// Why the run's result is wrong, or "" if it passed. `ref` is the sequential solve of the
// same settings: on the fixed mesh the elements and the answer must be its too. `kind` gets
// the failure's class.
std::string Check(const Draw& d, const nlohmann::json& run, const nlohmann::json& ref,
                  std::string* kind) {
  const auto& stats = run["stats"];
  if (stats.value("element_budget_reached", false) || stats.value("stopped_at_max_shots", false) ||
      stats["convergence"].get<double>() < d.convergence - 1e-9) {
    *kind = "not_converged";
    return "stopped at convergence " + Num(stats["convergence"].get<double>()) + " of " +
           Num(d.convergence);
  }
  const double gain = EnergyGain(run), core = EnergyGain(ref);
  if (gain > kGainLimit) {
    *kind = "energy_gained";
    return "created " + Num(100 * gain) + " % of the emitted energy, the sequential solve " +
           Num(100 * core) + " %";
  }
  if (!d.fixed_mesh) return "";
  *kind = "disagreement";
  if (run["stats"]["elements"] != ref["stats"]["elements"]) {
    return "elements " + run["stats"]["elements"].dump() + ", sequential " +
           ref["stats"]["elements"].dump() + " on the fixed mesh";
  }
  const auto& got = run["surfaces"];
  const auto& want = ref["surfaces"];
  if (got.size() != want.size()) return "surface count differs";
  // Surfaces with 1e-3 of a channel's power within 2 %; the power-weighted mean within
  // 0.5 %. (The order still moves what is left unshot: at convergence 0.999, dim faces.)
  for (int c = 0; c < 3; ++c) {
    double total = 0, deviation = 0;
    for (const auto& s : want) total += s["area"].get<double>() * s["radiosity"][c].get<double>();
    if (!(total > 0)) continue;
    for (size_t i = 0; i < want.size(); ++i) {
      const double a = want[i]["area"], w = want[i]["radiosity"][c], g = got[i]["radiosity"][c];
      deviation += a * std::fabs(g - w);
      if (a * w >= 1e-3 * total && std::fabs(g - w) > 0.02 * w) {
        return "surface '" + want[i]["name"].get<std::string>() + "' channel " +
               std::to_string(c) + ": " + Num(g) + ", sequential " + Num(w);
      }
    }
    if (deviation > 0.005 * total) {
      return "power-weighted deviation " + Num(100 * deviation / total) + " % (channel " +
             std::to_string(c) + ")";
    }
  }
  *kind = "";
  return "";
}

// The sequential solver is itself order-sensitive (README, "Known problems"): an answer on
// the fixed mesh that one of kOrderSeeds reordered sequential solves reaches too (or the
// sequential solve run to the convergence the run reached) is the core's, not the
// variant's. True if every surface of `run` with 1e-3 of a channel's power lies within
// [min - 2 %, max + 2 %] of `seeds`'.
constexpr int kOrderSeeds = 8;

bool WithinOrderings(const nlohmann::json& run, const std::vector<nlohmann::json>& seeds) {
  const auto& got = run["surfaces"];
  for (size_t i = 0; i < got.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      double lo = INFINITY, hi = -INFINITY, total = 0;
      for (const auto& s : seeds) {
        const double v = s["surfaces"][i]["radiosity"][c];
        lo = std::fmin(lo, v);
        hi = std::fmax(hi, v);
      }
      for (const auto& x : seeds[0]["surfaces"]) total += x["area"].get<double>() * x["radiosity"][c].get<double>();
      const double v = got[i]["radiosity"][c], a = got[i]["area"];
      if (a * hi >= 1e-3 * total && !(v >= 0.98 * lo && v <= 1.02 * hi)) return false;
    }
  }
  return true;
}

}  // namespace

CLI::App* AddStressCommand(CLI::App& app, StressArgs* args) {
  CLI::App* cmd = app.add_subcommand(
      "stress", "Random parallel solves under a watchdog, each checked against the sequential one");
  cmd->add_option("runs", args->runs, "How many random solves")->required();
  cmd->add_option("--seed", args->seed, "Seed of the draws (run k of seed s is always the same)")
      ->capture_default_str();
  cmd->add_option("--timeout", args->timeout, "Seconds a solve may take before it is a hang")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Keep the runs' JSON in this folder");
  cmd->add_option("--json", args->json, "Write the summary JSON here");
  cmd->add_option("--hrad", args->hrad, "The hrad binary to stress (default: this one)");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  return cmd;
}

int RunStressCommand(const StressArgs& args) {
  if (args.runs < 1) {
    std::fprintf(stderr, "hrad: error: stress needs at least 1 run\n");
    return 2;
  }
  PendingOutputs outputs;
  const int json_h = args.json.empty() ? -1 : outputs.Reserve(args.json);
  const std::string hrad = args.hrad.empty() ? SelfExecutable() : args.hrad;
  fs::path dir = args.out;
  const bool temporary = dir.empty();
  if (temporary) dir = fs::temp_directory_path() / ("hrad-stress-" + std::to_string(getpid()));
  fs::create_directories(dir);

  const auto start = std::chrono::steady_clock::now();
  std::map<std::string, int> failures_by_kind;
  nlohmann::json failures = nlohmann::json::array();
  std::map<std::string, std::string> references;  // sequential settings -> its JSON
  int passed = 0;
  double core_gain = -INFINITY;  // the most energy any sequential reference created
  int order_dependent = 0;  // off the paper-order answer, within sequential reorderings
  for (int k = 0; k < args.runs; ++k) {
    const Draw d = MakeDraw(args.seed, k);
    const std::string run_json = (dir / ("run-" + std::to_string(k) + ".json")).string();
    const std::vector<std::string> argv = SolveArgv(hrad, d, false, run_json);
    std::string kind, why;
    const ChildResult r = RunChild(argv, args.timeout);
    nlohmann::json result;
    if (r.timed_out) {
      kind = "hang";
      why = "no result after " + Num(args.timeout) + " s";
    } else if (!r.ok()) {
      kind = "crash";
      why = r.Reason() + (r.stderr_tail.empty() ? "" : ": " + r.stderr_tail.substr(0, 400));
    } else {
      result = ReadJson(run_json);
      const std::vector<std::string> seq = SolveArgv(hrad, d, true, "");
      const std::string key = QuotedCommand({seq.begin() + 2, seq.end() - 3});
      auto it = references.find(key);
      if (it == references.end()) {
        const std::string ref_json =
            (dir / ("sequential-" + std::to_string(references.size()) + ".json")).string();
        const ChildResult rr = RunChild(SolveArgv(hrad, d, true, ref_json), args.timeout);
        if (!rr.ok()) {
          std::fprintf(stderr, "stress: the sequential reference failed (%s): %s\n",
                       rr.Reason().c_str(),
                       QuotedCommand(SolveArgv(hrad, d, true, ref_json)).c_str());
          return 1;
        }
        it = references.emplace(key, ref_json).first;
        core_gain = std::fmax(core_gain, EnergyGain(ReadJson(ref_json)));
      }
      why = Check(d, result, ReadJson(it->second), &kind);
      if (kind == "disagreement") {
        // Does the sequential solver, reordered, get there too?
        std::vector<nlohmann::json> seeds{ReadJson(it->second)};
        bool all = true;
        for (int seed = 1; seed <= kOrderSeeds && all; ++seed) {
          const std::string seed_json = (dir / ("order-" + std::to_string(seed) + ".json")).string();
          all = RunChild(SolveArgv(hrad, d, true, seed_json, seed), args.timeout).ok();
          if (all) seeds.push_back(ReadJson(seed_json));
        }
        // Concurrent shots: the sequential solve taking as many shots at once as the run has
        // workers, each from a snapshot (SolveOptions::order_batch). Sixteen equal lamps on 16
        // threads all shoot from the first state; the smaller shots make fewer links (42,145
        // against 96,558 in transfer x16 on tiny-emitters:n=16) and another energy balance.
        if (all && d.variant != "element" && d.threads > 1) {
          const std::string batch_json = (dir / "batch.json").string();
          all = RunChild(SolveArgv(hrad, d, true, batch_json, 0, d.threads), args.timeout).ok();
          if (all) seeds.push_back(ReadJson(batch_json));
        }
        // Concurrent shots overshoot the target: a run that went further than the sequential
        // solve is compared with the sequential solve that goes as far too (hairline at
        // convergence 0.9: the sequential solve stops at 0.910 after 4 shots, creating
        // nothing; 9 threads reached 0.946-0.971 in 5-6 shots, and the sequential solve's
        // sixth shot creates 0.29 %, as the run did).
        const double reached = result["stats"]["convergence"].get<double>();
        if (all && reached > seeds[0]["stats"]["convergence"].get<double>()) {
          Draw further = d;
          further.convergence = reached;
          const std::string further_json = (dir / "further.json").string();
          all = RunChild(SolveArgv(hrad, further, true, further_json), args.timeout).ok();
          if (all) seeds.push_back(ReadJson(further_json));
        }
        if (all && WithinOrderings(result, seeds)) {
          ++order_dependent;
          if (!args.quiet) {
            std::fprintf(stderr, "stress: run %d is order-dependent, not a failure (%s; the "
                                 "sequential solver reordered, or run as far, gets there "
                                 "too): %s\n",
                         k, why.c_str(), QuotedCommand(argv).c_str());
          }
          kind.clear();
          why.clear();
        }
      }
    }
    if (why.empty()) {
      ++passed;
      if (args.out.empty()) fs::remove(run_json);
    } else {
      ++failures_by_kind[kind];
      std::fprintf(stderr, "stress: run %d FAILED (%s): %s\n  reproduce: %s\n", k, kind.c_str(),
                   why.c_str(), QuotedCommand(argv).c_str());
      failures.push_back({{"run", k}, {"kind", kind}, {"why", why}, {"command", QuotedCommand(argv)}});
    }
    if (!args.quiet && ((k + 1) % 25 == 0 || k + 1 == args.runs)) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "stress: %d/%d runs, %d failed, %.0f s\n", k + 1, args.runs,
                   k + 1 - passed, s);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto count = [&](const char* kind) {
    const auto it = failures_by_kind.find(kind);
    return it == failures_by_kind.end() ? 0 : it->second;
  };
  std::printf("stress: %d runs (seed %llu) in %.0f s: %d passed, %d hangs, %d crashes, %d not "
              "converged, %d energy gains, %d disagreements; %d order-dependent (%zu sequential "
              "references; the most energy one created: %.3g %%)\n",
              args.runs, static_cast<unsigned long long>(args.seed), seconds, passed,
              count("hang"), count("crash"), count("not_converged"), count("energy_gained"),
              count("disagreement"), order_dependent, references.size(), 100 * core_gain);
  if (json_h >= 0) {
    nlohmann::json j = {{"runs", args.runs},         {"seed", args.seed},
                        {"seconds", seconds},        {"passed", passed},
                        {"hangs", count("hang")},    {"crashes", count("crash")},
                        {"not_converged", count("not_converged")},
                        {"energy_gains", count("energy_gained")},
                        {"disagreements", count("disagreement")},
                        {"order_dependent", order_dependent},
                        {"sequential_references", references.size()},
                        {"sequential_energy_gain_max", core_gain},
                        {"failures", failures},      {"date", UtcTimestamp()}};
    outputs.Write(json_h, j.dump(1) + "\n");
    outputs.Commit();
  }
  if (temporary) fs::remove_all(dir);
  return passed == args.runs ? 0 : 3;
}

}  // namespace hrad
