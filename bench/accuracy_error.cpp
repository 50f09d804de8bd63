#include "bench/accuracy_error.h"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace hrad {
std::vector<SurfaceValue> SurfaceValues(const Solver& solver) {
  std::vector<SurfaceValue> out;
  for (const SurfaceResult& s : solver.SurfaceResults())
    out.push_back({s.name, s.area, Mean(s.radiosity), 0.0});
  return out;
}

std::vector<SurfaceValue> SurfaceValues(const std::vector<ExactRadiosity>& exact,
                                        const Scene& scene) {
  std::unordered_map<std::string, double> area;
  for (const Surface& s : scene.surfaces) {
    double a = 0;
    for (int p = s.first_patch; p < s.first_patch + s.patch_count; ++p) a += scene.patches[p].Area();
    area[s.name] = a;
  }
  std::vector<SurfaceValue> out;
  for (const ExactRadiosity& e : exact) {
    const auto it = area.find(e.surface);
    if (it == area.end())
      throw std::invalid_argument("exact answer for a surface the scene lacks: '" + e.surface + "'");
    out.push_back({e.surface, it->second, e.radiosity, e.error});
  }
  return out;
}

PointSamples SamplePoints(const Solver& solver, int k) {
  PointSamples out;
  const std::vector<Patch>& patches = solver.scene().patches;
  for (int p = 0; p < static_cast<int>(patches.size()); ++p) {
    const bool triangle = patches[p].shape == Shape::kTriangle;
    // Cells of the unit square; on triangles the k(k-1)/2 cells wholly inside, each of
    // area 1/k^2 of the square, stand for the triangle's area between them.
    const int cells = triangle ? k * (k - 1) / 2 : k * k;
    const double w = patches[p].Area() / cells;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        if (triangle && i + j >= k - 1) continue;
        const double s = (i + 0.5) / k, t = (j + 0.5) / k;
        out.radiosity.push_back(static_cast<float>(Mean(solver.RadiosityAt(p, s, t))));
        out.weight.push_back(static_cast<float>(w));
      }
  }
  return out;
}

AccuracyError CompareSurfaces(const std::vector<SurfaceValue>& solution,
                              const std::vector<SurfaceValue>& reference) {
  std::unordered_map<std::string, const SurfaceValue*> by_name;
  for (const SurfaceValue& s : solution) by_name[s.name] = &s;
  double norm1 = 0, norm2 = 0;
  for (const SurfaceValue& r : reference) {
    norm1 += r.area * std::abs(r.radiosity);
    norm2 += r.area * r.radiosity * r.radiosity;
  }
  AccuracyError e;
  if (norm1 <= 0) return e;
  double d1 = 0, d2 = 0, bar = 0;
  for (const SurfaceValue& r : reference) {
    const auto it = by_name.find(r.name);
    if (it == by_name.end())
      throw std::invalid_argument("the solution has no surface '" + r.name + "'");
    const double d = it->second->radiosity - r.radiosity;
    d1 += r.area * std::abs(d);
    d2 += r.area * d * d;
    bar += r.area * r.error;
    if (r.area * std::abs(r.radiosity) >= 1e-4 * norm1 && r.radiosity != 0) {
      const double rel = std::abs(d) / std::abs(r.radiosity);
      if (rel >= e.worst) {
        e.worst = rel;
        e.worst_surface = r.name;
      }
    }
  }
  e.l1 = d1 / norm1;
  e.l2 = norm2 > 0 ? std::sqrt(d2 / norm2) : 0;
  e.reference_error = bar / norm1;
  return e;
}

double PointwiseL1(const PointSamples& solution, const PointSamples& reference) {
  if (solution.radiosity.size() != reference.radiosity.size())
    throw std::invalid_argument("sample points differ between solution and reference");
  double d = 0, norm = 0;
  for (size_t i = 0; i < reference.radiosity.size(); ++i) {
    const double w = reference.weight[i];
    d += w * std::abs(double{solution.radiosity[i]} - reference.radiosity[i]);
    norm += w * std::abs(double{reference.radiosity[i]});
  }
  return norm > 0 ? d / norm : 0;
}

nlohmann::json ToJson(const AccuracyError& e) {
  nlohmann::json j = {{"l1", e.l1},
                      {"l2", e.l2},
                      {"worst", e.worst},
                      {"worst_surface", e.worst_surface},
                      {"reference_error", e.reference_error}};
  if (e.pointwise_l1 >= 0) j["pointwise_l1"] = e.pointwise_l1;
  return j;
}

}  // namespace hrad
