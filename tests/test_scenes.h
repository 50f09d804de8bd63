// Small scenes built in code for the solver's tests, with the closed forms they are checked
// against (Howell's catalogue of configuration factors).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "solver/shooting.h"
#include "solver/solver.h"

namespace hrad::testing {

// Howell C-11: directly opposed parallel a x b rectangles at distance c.
inline double FfParallel(double a, double b, double c) {
  const double X = a / c, Y = b / c;
  double t = std::log(std::sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y)));
  t += X * std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y));
  t += Y * std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X));
  return 2 / (std::numbers::pi * X * Y) * (t - X * std::atan(X) - Y * std::atan(Y));
}

// Howell C-14: from a w-wide plate to an adjoining h-high plate at 90 degrees, common edge l.
inline double FfPerpendicular(double l, double w, double h) {
  const double H = h / l, W = w / l;
  const double s = std::sqrt(H * H + W * W);
  const double a = W * std::atan(1 / W) + H * std::atan(1 / H) - s * std::atan(1 / s);
  const double A = (1 + W * W) * (1 + H * H) / (1 + W * W + H * H);
  const double B = std::pow(W * W * (1 + W * W + H * H) / ((1 + W * W) * (W * W + H * H)), W * W);
  const double C = std::pow(H * H * (1 + H * H + W * W) / ((1 + H * H) * (H * H + W * W)), H * H);
  return (a + 0.25 * std::log(A * B * C)) / (std::numbers::pi * W);
}

// Axis-aligned rectangle in the plane z, [x0,x1] x [y0,y1], facing +z (up) or -z.
inline std::vector<Vec3> RectZ(double x0, double x1, double y0, double y1, double z, bool up) {
  std::vector<Vec3> v = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  if (!up) std::swap(v[1], v[3]);
  return v;
}

// Emitter (E = 1, black) a x b at height c facing down over a grey (rho) receiver.
inline Scene ParallelPlates(double a, double b, double c, double rho = 0.5, double scale = 1) {
  SceneBuilder sb("parallel");
  sb.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
  sb.AddMaterial("grey", {rho, rho, rho}, {0, 0, 0});
  auto scaled = [scale](std::vector<Vec3> v) {
    for (Vec3& p : v) p *= scale;
    return v;
  };
  sb.AddSurface("emitter", "lamp", scaled(RectZ(0, a, 0, b, c, false)));
  sb.AddSurface("receiver", "grey", scaled(RectZ(0, a, 0, b, 0, true)));
  return std::move(sb).Build();
}

// Receiver w wide in z = 0 (normal +z), emitter h high in y = 0 (normal +y), common edge l
// along x.
inline Scene PerpendicularPlates(double l, double w, double h, double rho = 0.5) {
  SceneBuilder sb("perpendicular");
  sb.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
  sb.AddMaterial("grey", {rho, rho, rho}, {0, 0, 0});
  sb.AddSurface("emitter", "lamp", {{0, 0, 0}, {0, 0, h}, {l, 0, h}, {l, 0, 0}});
  sb.AddSurface("receiver", "grey", {{0, 0, 0}, {l, 0, 0}, {l, w, 0}, {0, w, 0}});
  return std::move(sb).Build();
}

// Closed unit cube, walls facing in, all emitting E and reflecting rho.
inline Scene Furnace(double rho, double emission) {
  SceneBuilder sb("furnace");
  sb.AddMaterial("wall", {rho, rho, rho}, {emission, emission, emission});
  sb.AddSurface("floor", "wall", RectZ(0, 1, 0, 1, 0, true));
  sb.AddSurface("ceiling", "wall", RectZ(0, 1, 0, 1, 1, false));
  sb.AddSurface("front", "wall", {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  sb.AddSurface("back", "wall", {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}});
  sb.AddSurface("left", "wall", {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}});
  sb.AddSurface("right", "wall", {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}});
  return std::move(sb).Build();
}

// A closed box (all surfaces reflective) with a two-sided occluder floating inside: every
// watt emitted is absorbed somewhere or still unshot.
inline Scene BoxWithOccluder() {  // also used by tools: keep self-contained
  SceneBuilder sb("box-occluder");
  sb.AddMaterial("lamp", {0.3, 0.3, 0.3}, {5, 5, 5});
  sb.AddMaterial("wall", {0.6, 0.5, 0.4}, {0, 0, 0});
  sb.AddMaterial("block", {0.2, 0.7, 0.2}, {0, 0, 0});
  sb.AddSurface("floor", "wall", RectZ(0, 2, 0, 2, 0, true));
  sb.AddSurface("ceiling-lamp", "lamp", RectZ(0.8, 1.2, 0.8, 1.2, 2, false));
  // The ceiling around the lamp as four rectangles.
  sb.AddSurface("ceiling-a", "wall", RectZ(0, 0.8, 0, 2, 2, false));
  sb.AddSurface("ceiling-b", "wall", RectZ(1.2, 2, 0, 2, 2, false));
  sb.AddSurface("ceiling-c", "wall", RectZ(0.8, 1.2, 0, 0.8, 2, false));
  sb.AddSurface("ceiling-d", "wall", RectZ(0.8, 1.2, 1.2, 2, 2, false));
  sb.AddSurface("front", "wall", {{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0}});
  sb.AddSurface("back", "wall", {{0, 2, 0}, {2, 2, 0}, {2, 2, 2}, {0, 2, 2}});
  sb.AddSurface("left", "wall", {{0, 0, 0}, {0, 2, 0}, {0, 2, 2}, {0, 0, 2}});
  sb.AddSurface("right", "wall", {{2, 0, 0}, {2, 0, 2}, {2, 2, 2}, {2, 2, 0}});
  sb.AddSurface("plate-top", "block", RectZ(0.6, 1.4, 0.5, 1.3, 1.0, true));
  sb.AddSurface("plate-bottom", "block", RectZ(0.6, 1.4, 0.5, 1.3, 1.0, false));
  return std::move(sb).Build();
}

struct Solved {
  std::vector<SurfaceResult> surfaces;
  SolveStats stats;
  EnergyAccount energy;
  Effects effects;

  const SurfaceResult& Get(const std::string& name) const {
    for (const SurfaceResult& s : surfaces)
      if (s.name == name) return s;
    throw std::runtime_error("no surface " + name);
  }
};

inline Solved Solve(Scene scene, const SolveOptions& options) {
  Solver solver(std::move(scene), options);
  Solved out;
  out.stats = RunShooting(solver);
  out.surfaces = solver.SurfaceResults();
  out.energy = solver.Energy();
  out.effects = solver.effects();
  return out;
}

inline double RelativeError(double got, double want) {
  return std::abs(got - want) / std::abs(want);
}

}  // namespace hrad::testing
