// How far a solution is from a reference: the error measures of `hrad accuracy`.
//
// Two kinds of reference. Exact answers (analytic scenes) give the area-average radiosity of
// some surfaces, each with the bound of its own error. A converged reference solution (any
// other scene) gives every surface's average and, finer, the radiosity at fixed sample
// points on every patch, so errors that cancel in a surface's average still count.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/builtin.h"
#include "solver/solver.h"

namespace hrad {

// A surface's area-average radiosity, mean over the colour channels.
struct SurfaceValue {
  std::string name;
  double area = 0;
  double radiosity = 0;
  double error = 0;  // the reference's own error bound (exact answers), else 0
};

// Radiosity at fixed points of every patch: a k x k grid of cell centres in the patch's
// (s, t) square, those with s + t < 1 on triangles. `weight` is the area each point stands
// for. The same scene and k give the same points, so two solutions compare point by point.
struct PointSamples {
  std::vector<float> radiosity;  // mean over channels
  std::vector<float> weight;     // m^2
};

std::vector<SurfaceValue> SurfaceValues(const Solver& solver);
std::vector<SurfaceValue> SurfaceValues(const std::vector<ExactRadiosity>& exact,
                                        const Scene& scene);
PointSamples SamplePoints(const Solver& solver, int k);

struct AccuracyError {
  double l1 = 0;     // sum A |B - B_ref| / sum A B_ref over the reference's surfaces
  double l2 = 0;     // sqrt(sum A (B - B_ref)^2 / sum A B_ref^2)
  double worst = 0;  // largest |B - B_ref| / B_ref over surfaces carrying >= 1e-4 of sum A B_ref
  std::string worst_surface;
  double reference_error = 0;  // sum A err_ref / sum A B_ref: below this, differences are noise
  double pointwise_l1 = -1;    // over the sample points; -1 when the reference has none
};

// Throws std::invalid_argument if a reference surface is missing from `solution`.
AccuracyError CompareSurfaces(const std::vector<SurfaceValue>& solution,
                              const std::vector<SurfaceValue>& reference);
// Relative L1 over points; the two must come from the same scene and k.
double PointwiseL1(const PointSamples& solution, const PointSamples& reference);

nlohmann::json ToJson(const AccuracyError& e);

}  // namespace hrad
