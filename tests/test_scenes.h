// Small scenes built in code for the solver's tests, with the closed forms they are checked
// against (Howell's catalogue of configuration factors).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "scenes/reference_form_factor.h"
#include "scenes/scene.h"
#include "solver/shooting.h"
#include "solver/solver.h"

namespace hrad::testing {

using hrad::FfParallel;
using hrad::FfPerpendicular;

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

// No solve creates energy, in any channel: absorbed + unshot <= emitted (1 + 1e-4) (the
// core's conservation account, Solver::SettleShot, keeps it at or below emitted).
inline void ExpectNoEnergyGained(const EnergyAccount& e, const std::string& what = "") {
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(e.absorbed[c] + e.unshot[c], e.emitted[c] * (1 + 1e-4))
        << what << " channel " << c << ": absorbed " << e.absorbed[c] << " unshot " << e.unshot[c]
        << " emitted " << e.emitted[c];
}

// Solves coarsely (epsilon 0.05, convergence 0.9): it must converge and, the scene being
// closed or open, create no energy.
inline void ExpectSolvesWithoutGain(const Scene& scene) {
  SolveOptions o;
  o.epsilon = 0.05;
  o.convergence = 0.9;
  const Solved r = Solve(scene, o);
  EXPECT_GE(r.stats.convergence, 0.9);
  ExpectNoEnergyGained(r.energy, scene.name);
}

inline double RelativeError(double got, double want) {
  return std::abs(got - want) / std::abs(want);
}

// The office on its fixed mesh (epsilon 1), solved in two shooting orders: every channel of
// a surface with at least 1e-4 of the scene's power within `tolerance`, every other one
// within 5 tolerances. The mesh cannot move, but what an internal emitter element shoots
// still depends on how its unshot light is spread when it shoots (the order): faces with
// 3e-6 of the power move by up to 3 %. A lost or doubled transfer moves far more.
template <typename Report>
void ExpectFixedMeshAgrees(const std::vector<SurfaceResult>& got,
                           const std::vector<SurfaceResult>& want, double tolerance,
                           Report&& report) {
  for (int ch = 0; ch < 3; ++ch) {
    double total = 0;
    for (const SurfaceResult& r : want) total += r.area * r.radiosity[ch];
    for (size_t i = 0; i < want.size(); ++i) {
      const double w = want[i].radiosity[ch];
      const double t = want[i].area * w >= 1e-4 * total ? tolerance : 5 * tolerance;
      report(std::abs(got[i].radiosity[ch] - w) <= t * w, want[i].name, ch, got[i].radiosity[ch], w);
    }
  }
}

}  // namespace hrad::testing
