#include "bench/accuracy_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "bench/accuracy_error.h"
#include "bench/machine_load.h"
#include "bench/output_file.h"
#include "bench/topology.h"
#include "scenes/builtin.h"
#include "scenes/load.h"
#include "solver/shooting.h"

namespace hrad {
namespace {

using nlohmann::json;

// One solve's measurements.
struct Sample {
  double wall_seconds = 0;
  json stats;
  std::vector<SurfaceValue> surfaces;
  PointSamples points;
};

std::string MachineName() {
  if (const char* m = std::getenv("HRAD_MACHINE"); m != nullptr && *m != '\0') return m;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string h = host;
  if (const size_t dot = h.find('.'); dot != std::string::npos) h.resize(dot);
  return h + "-" + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + "cpu";
}

// A measured solve takes the arguments' receiver detail; the reference does not.
SolveOptions Options(const AccuracyArgs& a, int order, double epsilon, bool measured = false,
                     int64_t seed = 0) {
  SolveOptions o;
  o.visibility_seed = seed;
  o.order = order;
  o.epsilon = epsilon;
  o.convergence = a.convergence;
  o.min_area = a.min_area;
  if (measured) {
    o.receiver_detail = a.receiver_detail;
    o.sibling_share = a.sibling_share;
  }
  if (!ParseVisibilityDraws(a.visibility_draws, &o.fresh_visibility))
    throw std::invalid_argument("--visibility-draws must be frozen or fresh, got '" +
                                a.visibility_draws + "'");
  if (const std::string why = o.Validate(); !why.empty()) throw std::invalid_argument(why);
  return o;
}

Sample Solve(const Scene& scene, const SolveOptions& o, int samples_per_side) {
  const auto t0 = std::chrono::steady_clock::now();  // set-up (BVH, hierarchies) counts too
  Solver solver(Scene(scene), o);
  const SolveStats st = RunShooting(solver);
  const auto t1 = std::chrono::steady_clock::now();
  Sample s;
  s.wall_seconds = std::chrono::duration<double>(t1 - t0).count();
  const EnergyAccount e = solver.Energy();
  const double emitted = (e.emitted[0] + e.emitted[1] + e.emitted[2]) / 3;
  const double kept = (e.absorbed[0] + e.absorbed[1] + e.absorbed[2] + e.unshot[0] +
                       e.unshot[1] + e.unshot[2]) / 3;
  const MemoryStats m = solver.allocator().Stats();
  s.stats = {{"solve_seconds", st.wall_seconds},
             {"shots", st.shooting_iterations},
             {"convergence", st.convergence},
             {"elements", st.elements},
             {"leaves", st.leaves},
             {"links", st.counters.links},
             {"transfers", st.counters.transfers},
             {"rays", st.counters.rays + st.counters.cull_rays},
             {"element_bytes", m.bytes_in_use},
             // (absorbed + unshot - emitted) / emitted: > 0 is energy gained; < 0 in an open
             // scene is light that escaped.
             {"energy_balance", emitted > 0 ? (kept - emitted) / emitted : 0.0},
             {"element_budget_reached", st.element_budget_reached}};
  s.surfaces = SurfaceValues(solver);
  if (samples_per_side > 0) s.points = SamplePoints(solver, samples_per_side);
  return s;
}

json SurfacesJson(const std::vector<SurfaceValue>& v) {
  json a = json::array();
  for (const SurfaceValue& s : v) a.push_back({s.name, s.area, s.radiosity});
  return a;
}

std::vector<SurfaceValue> SurfacesFromJson(const json& a) {
  std::vector<SurfaceValue> v;
  for (const json& s : a) v.push_back({s.at(0).get<std::string>(), s.at(1), s.at(2), 0.0});
  return v;
}

// The converged reference: from DIR/reference.json when its key matches, else solved now
// (with a check solve at 4x its epsilon, whose distance estimates the reference's own error)
// and cached.
struct Reference {
  json description;
  std::vector<SurfaceValue> surfaces;
  PointSamples points;
};

Reference SolvedReference(const AccuracyArgs& a, const Scene& scene, double epsilon) {
  const json key = {{"scene", a.scene},           {"order", a.reference_order},
                    {"epsilon", epsilon},         {"convergence", a.convergence},
                    {"min_area", a.min_area},     {"samples_per_side", a.samples_per_side},
                    {"visibility_draws", a.visibility_draws}, {"hrad_version", HRAD_VERSION}};
  const std::string path = a.out + "/reference.json";
  Reference r;
  if (std::ifstream in(path); in) {
    try {
      const json cached = json::parse(in);
      if (cached.at("key") == key) {
        r.description = cached.at("description");
        r.surfaces = SurfacesFromJson(cached.at("surfaces"));
        r.points.radiosity = cached.at("points").at("radiosity").get<std::vector<float>>();
        r.points.weight = cached.at("points").at("weight").get<std::vector<float>>();
        if (!a.quiet) std::fprintf(stderr, "accuracy: reference from %s\n", path.c_str());
        return r;
      }
    } catch (const json::exception&) {
      // Unreadable or stale: solve again.
    }
  }
  if (!a.quiet)
    std::fprintf(stderr, "accuracy: reference solve, order %d, epsilon %g ...\n",
                 a.reference_order, epsilon);
  Sample ref = Solve(scene, Options(a, a.reference_order, epsilon), a.samples_per_side);
  if (!a.quiet)
    std::fprintf(stderr, "accuracy: reference: %.1f s, %lld elements; check at epsilon %g ...\n",
                 ref.wall_seconds, static_cast<long long>(ref.stats["elements"].get<int64_t>()),
                 4 * epsilon);
  const Sample check = Solve(scene, Options(a, a.reference_order, 4 * epsilon), a.samples_per_side);
  AccuracyError ce = CompareSurfaces(check.surfaces, ref.surfaces);
  ce.pointwise_l1 = PointwiseL1(check.points, ref.points);
  r.description = {{"kind", "solution"},
                   {"settings",
                    {{"order", a.reference_order}, {"epsilon", epsilon},
                     {"convergence", a.convergence}, {"visibility_draws", a.visibility_draws}}},
                   {"wall_seconds", ref.wall_seconds},
                   {"stats", ref.stats},
                   {"check", {{"epsilon", 4 * epsilon}, {"error", ToJson(ce)}}},
                   {"note", "the check is the same order at 4x the epsilon; its distance to the "
                            "reference bounds what the figures can resolve"}};
  r.surfaces = std::move(ref.surfaces);
  r.points = std::move(ref.points);
  const json cached = {{"key", key},
                       {"description", r.description},
                       {"surfaces", SurfacesJson(r.surfaces)},
                       {"points", {{"radiosity", r.points.radiosity}, {"weight", r.points.weight}}}};
  WriteFileWhole(path, cached.dump() + "\n");
  return r;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Mean, standard deviation (n - 1), min and max of one error measure over the seeds.
json Spread(const std::vector<AccuracyError>& errors, double AccuracyError::*measure) {
  double sum = 0, lo = 1e300, hi = -1e300;
  for (const AccuracyError& e : errors) {
    sum += e.*measure;
    lo = std::min(lo, e.*measure);
    hi = std::max(hi, e.*measure);
  }
  const double mean = sum / errors.size();
  double ss = 0;
  for (const AccuracyError& e : errors) ss += (e.*measure - mean) * (e.*measure - mean);
  const double sd = errors.size() > 1 ? std::sqrt(ss / (errors.size() - 1)) : 0.0;
  return {{"mean", mean}, {"sd", sd}, {"min", lo}, {"max", hi}};
}

}  // namespace

int RunAccuracy(const AccuracyArgs& a) {
  if (a.orders.empty() || a.epsilons.empty())
    throw std::invalid_argument("--orders and --epsilons need at least one value each");
  for (int o : a.orders)
    if (o < 1 || o > 3) throw std::invalid_argument("--orders: order must be 1, 2 or 3");
  for (double e : a.epsilons)
    if (!(e > 0 && e < 1)) throw std::invalid_argument("--epsilons: each must be in (0, 1)");
  if (a.repetitions < 1 || a.repetitions > 100)
    throw std::invalid_argument("--repetitions must be in [1, 100]");
  if (a.visibility_seeds < 1 || a.visibility_seeds > 1000)
    throw std::invalid_argument("--visibility-seeds must be in [1, 1000]");
  if (a.reference_order < 1 || a.reference_order > 3)
    throw std::invalid_argument("--reference-order must be 1, 2 or 3");
  if (a.samples_per_side < 1 || a.samples_per_side > 64)
    throw std::invalid_argument("--samples-per-side must be in [1, 64]");
  if (a.out.empty()) throw std::invalid_argument("--out DIR is required");
  // Validates convergence, min-area and receiver-detail up front.
  Options(a, a.orders[0], a.epsilons[0], /*measured=*/true);

  const Scene scene = LoadScene(a.scene);
  // Made with its parents, as sweep, regress and stress make theirs.
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  if (ec || !std::filesystem::is_directory(a.out))
    throw std::invalid_argument("--out: cannot create directory '" + a.out + "'");
  PendingOutputs outputs;
  int handle = -1;
  try {
    handle = outputs.Reserve(a.out + "/accuracy.json");
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }

  // The reference.
  const std::vector<ExactRadiosity> exact =
      FindBuiltinScene(a.scene.substr(0, a.scene.find(':'))) ? BuiltinExactAnswers(a.scene)
                                                             : std::vector<ExactRadiosity>{};
  Reference ref;
  if (!exact.empty()) {
    ref.surfaces = SurfaceValues(exact, scene);
    ref.description = {{"kind", "exact"}, {"surfaces", exact.size()}};
  } else {
    const double eps_ref = a.reference_epsilon > 0
                               ? a.reference_epsilon
                               : 0.25 * *std::min_element(a.epsilons.begin(), a.epsilons.end());
    ref = SolvedReference(a, scene, eps_ref);
  }
  const int k = exact.empty() ? a.samples_per_side : 0;

  struct Point {
    int order;
    double epsilon;
    std::vector<double> walls, loads;
    json stats, error;
    std::vector<AccuracyError> seed_errors;  // seeds 0 .. visibility_seeds - 1
  };
  std::vector<Point> points;
  for (int o : a.orders)
    for (double e : a.epsilons) points.push_back({o, e, {}, {}, {}, {}, {}});
  const int total = static_cast<int>(points.size()) * a.repetitions;
  auto error_of = [&](const Sample& s) {
    AccuracyError err = CompareSurfaces(s.surfaces, ref.surfaces);
    if (k > 0) err.pointwise_l1 = PointwiseL1(s.points, ref.points);
    return err;
  };
  int done = 0;
  for (int rep = 0; rep < a.repetitions; ++rep)
    for (Point& p : points) {
      const double load_before = SampleMachine().load_average;
      const Sample s = Solve(scene, Options(a, p.order, p.epsilon, /*measured=*/true), k);
      p.walls.push_back(s.wall_seconds);
      p.loads.push_back(std::max(load_before, SampleMachine().load_average));
      if (rep == 0) {  // solves are deterministic: the answer and counters are the same
        const AccuracyError err = error_of(s);
        p.stats = s.stats;
        p.error = ToJson(err);
        p.seed_errors.push_back(err);
        for (int seed = 1; seed < a.visibility_seeds; ++seed) {  // untimed
          p.seed_errors.push_back(
              error_of(Solve(scene, Options(a, p.order, p.epsilon, /*measured=*/true, seed), k)));
        }
      }
      ++done;
      if (!a.quiet) {
        char pointwise[64] = "";
        if (k > 0)
          std::snprintf(pointwise, sizeof pointwise, ", pointwise %.3g %%",
                        100 * p.error["pointwise_l1"].get<double>());
        char seeds[96] = "";
        if (rep == 0 && a.visibility_seeds > 1) {
          const json l1 = Spread(p.seed_errors, &AccuracyError::l1);
          std::snprintf(seeds, sizeof seeds, ", over %d seeds %.3g +- %.2g %%", a.visibility_seeds,
                        100 * l1["mean"].get<double>(), 100 * l1["sd"].get<double>());
        }
        std::fprintf(stderr, "accuracy: [%d/%d] order %d, epsilon %g: %.2f s, %lld elements, "
                             "L1 %.3g %%%s%s\n",
                     done, total, p.order, p.epsilon, s.wall_seconds,
                     static_cast<long long>(s.stats["elements"].get<int64_t>()),
                     100 * p.error["l1"].get<double>(), pointwise, seeds);
      }
    }

  json j;
  j["hrad_version"] = HRAD_VERSION;
  j["scene"] = a.scene;
  j["machine"] = {{"name", MachineName()}, {"topology", TopologyJson()}};
  j["settings"] = {{"convergence", a.convergence}, {"min_area", a.min_area},
                   {"receiver_detail", a.receiver_detail},
                   {"sibling_share", a.sibling_share},
                   {"visibility_draws", a.visibility_draws},
                   {"repetitions", a.repetitions}, {"visibility_seeds", a.visibility_seeds},
                   {"samples_per_side", k}};
  j["reference"] = ref.description;
  j["points"] = json::array();
  for (const Point& p : points) {
    json pj = p.stats;
    pj["order"] = p.order;
    pj["epsilon"] = p.epsilon;
    pj["sibling_share"] = Options(a, p.order, p.epsilon, true).SiblingShare();  // in effect
    pj["wall_seconds"] = Median(p.walls);
    pj["wall_min"] = *std::min_element(p.walls.begin(), p.walls.end());
    pj["wall_max"] = *std::max_element(p.walls.begin(), p.walls.end());
    pj["load_average_max"] = *std::max_element(p.loads.begin(), p.loads.end());
    pj["error"] = p.error;
    if (a.visibility_seeds > 1) {
      json spread = {{"seeds", a.visibility_seeds},
                     {"l1", Spread(p.seed_errors, &AccuracyError::l1)},
                     {"l2", Spread(p.seed_errors, &AccuracyError::l2)},
                     {"worst", Spread(p.seed_errors, &AccuracyError::worst)}};
      if (k > 0) spread["pointwise_l1"] = Spread(p.seed_errors, &AccuracyError::pointwise_l1);
      pj["error_over_seeds"] = spread;
    }
    j["points"].push_back(pj);
  }
  outputs.Write(handle, j.dump(1) + "\n");
  outputs.Commit();
  if (!a.quiet) std::fprintf(stderr, "accuracy: wrote %s/accuracy.json\n", a.out.c_str());
  return 0;
}

}  // namespace hrad
