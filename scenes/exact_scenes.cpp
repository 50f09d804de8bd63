// Built-in scenes with exact answers: parallel and perpendicular plates (Howell's closed
// forms), plates with occluders between them (the reference cubature), the furnace.
// Metres; every surface one-sided, counter-clockwise seen from its lit side.
#include <cmath>
#include <numbers>
#include <string>

#include "scenes/builtin.h"
#include "scenes/reference_form_factor.h"

namespace hrad {
namespace {

constexpr double kGrey = 0.5;  // the receivers' reflectance

Scene ParallelPlates(const SceneParameters& params) {
  const double d = PositiveParameter(params, "distance");
  const double w = PositiveParameter(params, "width");
  const double h = PositiveParameter(params, "height");
  SceneBuilder b("parallel-plates");
  b.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
  b.AddMaterial("grey", {kGrey, kGrey, kGrey}, {0, 0, 0});
  b.AddSurface("emitter", "lamp", {{0, 0, d}, {0, h, d}, {w, h, d}, {w, 0, d}});   // faces -z
  b.AddSurface("receiver", "grey", {{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}});  // faces +z
  return std::move(b).Build();
}

Scene PerpendicularPlates(const SceneParameters& params) {
  const double l = PositiveParameter(params, "length");
  const double w = PositiveParameter(params, "width");
  const double h = PositiveParameter(params, "height");
  SceneBuilder b("perpendicular-plates");
  b.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
  b.AddMaterial("grey", {kGrey, kGrey, kGrey}, {0, 0, 0});
  b.AddSurface("emitter", "lamp", {{0, 0, 0}, {0, 0, h}, {l, 0, h}, {l, 0, 0}});   // faces +y
  b.AddSurface("receiver", "grey", {{0, 0, 0}, {l, 0, 0}, {l, w, 0}, {0, w, 0}});  // faces +z
  return std::move(b).Build();
}

// The occluders of occluded-plates, between a unit emitter at z = 1 (facing down) and a
// unit receiver at z = 0: black, so the receiver's radiosity is rho E F exactly.
std::vector<ConvexPolygon> Occluders(const std::string& kind) {
  auto rect_z = [](double x0, double x1, double y0, double y1, double z) {
    return ConvexPolygon{{{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}}};  // faces -z
  };
  if (kind == "centred") return {rect_z(0.25, 0.75, 0.25, 0.75, 0.5)};
  if (kind == "offset") return {rect_z(0.45, 0.95, 0.1, 0.6, 0.4)};
  if (kind == "strip") return {rect_z(-1, 2, 0.3, 0.7, 0.5)};
  if (kind == "pair") return {rect_z(0.1, 0.5, 0.2, 0.6, 0.3), rect_z(0.3, 0.8, 0.4, 0.9, 0.6)};
  if (kind == "grille") {
    // Eight bars 0.04 wide across the pair, 0.2 above the receiver: a blind whose shadow
    // stripes are as far apart as the nodes of a refined receiver element.
    std::vector<ConvexPolygon> bars;
    for (int k = 0; k < 8; ++k) {
      const double y = (k + 0.5) / 8;
      bars.push_back(rect_z(-1, 2, y - 0.02, y + 0.02, 0.2));
    }
    return bars;
  }
  if (kind == "tilted") {
    // A 0.5 square about (0.5, 0.5, 0.5), turned 30 degrees about the x axis.
    const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
    auto p = [&](double x, double y) { return Vec3{0.5 + x, 0.5 + y * c, 0.5 + y * s}; };
    return {ConvexPolygon{{p(-0.25, -0.25), p(-0.25, 0.25), p(0.25, 0.25), p(0.25, -0.25)}}};
  }
  if (kind == "touching") {
    // A wall standing on the receiver across its middle, 0.4 high.
    return {ConvexPolygon{{{0.2, 0.5, 0}, {0.8, 0.5, 0}, {0.8, 0.5, 0.4}, {0.2, 0.5, 0.4}}}};
  }
  throw SceneError({}, "parameter 'occluder' must be centred, offset, strip, pair, grille, "
                       "tilted or touching, got '" + kind + "'");
}

Scene OccludedPlates(const SceneParameters& params) {
  const std::vector<ConvexPolygon> occluders = Occluders(params.at("occluder"));
  const double scale = PositiveParameter(params, "scale");
  auto scaled = [scale](std::vector<Vec3> v) {
    for (Vec3& p : v) p *= scale;
    return v;
  };
  SceneBuilder b("occluded-plates");
  b.AddMaterial("lamp", {0, 0, 0}, {1, 1, 1});
  b.AddMaterial("grey", {kGrey, kGrey, kGrey}, {0, 0, 0});
  b.AddMaterial("black", {0, 0, 0}, {0, 0, 0});
  b.AddSurface("emitter", "lamp", scaled({{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}));
  b.AddSurface("receiver", "grey", scaled({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
  for (size_t i = 0; i < occluders.size(); ++i)
    b.AddSurface("occluder" + std::to_string(i), "black", scaled(occluders[i].v));
  return std::move(b).Build();
}

std::string FloorTile(int i, int j) { return "floor." + std::to_string(i) + "." + std::to_string(j); }

Scene Furnace(const SceneParameters& params) {
  const double rho = NumberParameter(params, "reflectance");
  const double e = NumberParameter(params, "emission");
  const double l = PositiveParameter(params, "length");
  SceneBuilder b("furnace");
  b.AddMaterial("wall", {rho, rho, rho}, {e, e, e});
  // A 1 x 1 x length box (the unit cube by default), every wall facing its centre.
  // The floor as one surface, or as n x n tiles ("floor.i.j"): coplanar neighbours see
  // nothing of each other, so the exact answer is the same.
  const int n = IntParameter(params, "tiles", 1, 64);
  if (n == 1) b.AddSurface("floor", "wall", {{0, 0, 0}, {1, 0, 0}, {1, l, 0}, {0, l, 0}});
  else
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double x0 = double(i) / n, x1 = double(i + 1) / n;
        const double y0 = l * j / n, y1 = l * (j + 1) / n;
        b.AddSurface(FloorTile(i, j), "wall", {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}});
      }
  b.AddSurface("ceiling", "wall", {{0, l, 1}, {1, l, 1}, {1, 0, 1}, {0, 0, 1}});
  b.AddSurface("front", "wall", {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  b.AddSurface("back", "wall", {{0, l, 0}, {1, l, 0}, {1, l, 1}, {0, l, 1}});
  b.AddSurface("left", "wall", {{0, 0, 0}, {0, l, 0}, {0, l, 1}, {0, 0, 1}});
  b.AddSurface("right", "wall", {{1, 0, 0}, {1, 0, 1}, {1, l, 1}, {1, l, 0}});
  return std::move(b).Build();
}

}  // namespace

std::vector<BuiltinScene> ExactAnswerScenes() {
  BuiltinScene parallel{
      "parallel-plates",
      "emitter (E = 1) above a receiver (rho = 0.5), directly opposed; exact form factor",
      {{"distance", "1", "gap between the plates (m)"},
       {"width", "1", "plate extent along x (m)"},
       {"height", "1", "plate extent along y (m)"}},
      ParallelPlates};
  parallel.exact = [](const SceneParameters& p) {
    const double f = FfParallel(PositiveParameter(p, "width"), PositiveParameter(p, "height"),
                                PositiveParameter(p, "distance"));
    return std::vector<ExactRadiosity>{{"receiver", kGrey * f, 0}};
  };
  BuiltinScene perpendicular{
      "perpendicular-plates",
      "emitter (E = 1) and receiver (rho = 0.5) at right angles on a shared edge; exact form "
      "factor",
      {{"length", "1", "shared edge, along x (m)"},
       {"width", "1", "receiver extent away from the edge (m)"},
       {"height", "1", "emitter extent away from the edge (m)"}},
      PerpendicularPlates};
  perpendicular.exact = [](const SceneParameters& p) {
    const double f = FfPerpendicular(PositiveParameter(p, "length"), PositiveParameter(p, "width"),
                                     PositiveParameter(p, "height"));
    return std::vector<ExactRadiosity>{{"receiver", kGrey * f, 0}};
  };
  BuiltinScene occluded{
      "occluded-plates",
      "unit emitter (E = 1) 1 m above a unit receiver (rho = 0.5), black occluders between; "
      "exact answer by the reference cubature (scenes/reference_form_factor.h)",
      {{"occluder", "centred",
        "centred (0.5 square at mid-height), offset, strip (across the whole pair), pair (two "
        "overlapping squares), grille (eight bars 0.04 wide, 0.2 above the receiver), tilted "
        "(30 degrees) or touching (a wall standing on the receiver)"},
       {"scale", "1", "every length multiplied by this"}},
      OccludedPlates};
  occluded.exact = [](const SceneParameters& p) {
    PositiveParameter(p, "scale");  // validated; the form factor does not depend on it
    const ConvexPolygon emitter{{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}}};
    const ConvexPolygon receiver{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}};
    const ReferenceValue f = ReferenceFormFactor(receiver, emitter, Occluders(p.at("occluder")));
    return std::vector<ExactRadiosity>{{"receiver", kGrey * f.value, kGrey * f.error}};
  };
  BuiltinScene furnace{
      "furnace",
      "closed box of identical emitting walls; exact answer B = E / (1 - rho)",
      {{"reflectance", "0.5", "wall reflectance rho, in [0, 1)"},
       {"emission", "1", "wall exitance E (W/m^2)"},
       {"length", "1", "extent along y (m): 1 is the unit cube, more an elongated box"},
       {"tiles", "1", "the floor as n x n tiles (integer, 1-64)"}},
      Furnace};
  furnace.exact = [](const SceneParameters& p) {
    const double rho = NumberParameter(p, "reflectance");
    if (!(rho >= 0 && rho < 1)) throw SceneError({}, "parameter 'reflectance' must be in [0, 1)");
    const double b = NumberParameter(p, "emission") / (1 - rho);
    std::vector<ExactRadiosity> out;
    for (const char* wall : {"ceiling", "front", "back", "left", "right"}) out.push_back({wall, b, 0});
    const int n = IntParameter(p, "tiles", 1, 64);
    if (n == 1) out.push_back({"floor", b, 0});
    else
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) out.push_back({FloorTile(i, j), b, 0});
    return out;
  };
  return {parallel, perpendicular, occluded, furnace};
}

}  // namespace hrad
