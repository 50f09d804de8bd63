// Built-in hard cases: closed rooms with what breaks quadrature, visibility or tolerances
// (touching and nearly coplanar surfaces, slivers, thousands of tiny emitters, an emitter a
// hair's breadth from its receiver, a bright furnished box), each with a `scale` so a scene
// can be tried from 1e-3 to 1e4 m. Closed: every watt emitted is absorbed or still unshot.
#include <cmath>
#include <string>

#include "scenes/box_assembly.h"
#include "scenes/builtin.h"

namespace hrad {
namespace {

constexpr double kRoom = 2;  // the rooms are 2 m cubes

Bounds3 Box(double x0, double x1, double y0, double y1, double z0, double z1) {
  Bounds3 b;
  b.Add({x0, y0, z0});
  b.Add({x1, y1, z1});
  return b;
}

// The room, its flush ceiling lamp (0.5 m square, 10 W/m^2) and the materials.
void Room(SceneBuilder& b, BoxAssembly& a, double rho) {
  b.AddMaterial("wall", {rho, rho, rho}, {0, 0, 0});
  b.AddMaterial("lamp", {0.5, 0.5, 0.5}, {10, 10, 10});
  a.Room(Box(0, kRoom, 0, kRoom, 0, kRoom), "wall", "wall", "wall");
  a.Inlay("lamp", 2, -1, kRoom, 0.75, 1.25, 0.75, 1.25, "lamp");
}

Scene Finish(SceneBuilder&& b, const BoxAssembly& a, const SceneParameters& params) {
  a.Emit(b, PositiveParameter(params, "scale"));
  return std::move(b).Build();
}

Scene TouchingBoxes(const SceneParameters& params) {
  SceneBuilder b("touching-boxes");
  BoxAssembly a;
  Room(b, a, NumberParameter(params, "reflectance"));
  b.AddMaterial("box", {0.6, 0.6, 0.6}, {0, 0, 0});
  // A block on the floor, a smaller one against its east face, a third on top of both: faces
  // meet at right angles along shared edges and lie face to face where the blocks touch.
  a.Box("a", Box(0.4, 1.0, 0.6, 1.2, 0, 0.6), "box");
  a.Box("b", Box(1.0, 1.4, 0.7, 1.1, 0, 0.4), "box");
  a.Box("c", Box(0.7, 1.3, 0.8, 1.0, 0.6, 0.9), "box");
  return Finish(std::move(b), a, params);
}

Scene CoplanarOverlap(const SceneParameters& params) {
  const double gap = PositiveParameter(params, "gap") * kRoom;
  SceneBuilder b("coplanar-overlap");
  BoxAssembly a;
  Room(b, a, NumberParameter(params, "reflectance"));
  b.AddMaterial("rug", {0.3, 0.3, 0.3}, {0, 0, 0});
  // A rug lying `gap` above the floor it overlaps, and a poster `gap` off the north wall:
  // two thin boxes, nearly coplanar with the surfaces behind them.
  a.Box("rug", Box(0.5, 1.5, 0.5, 1.5, gap, 2 * gap), "rug");
  a.Box("poster", Box(0.6, 1.4, kRoom - 2 * gap, kRoom - gap, 0.8, 1.6), "rug");
  return Finish(std::move(b), a, params);
}

Scene Slivers(const SceneParameters& params) {
  const double aspect = PositiveParameter(params, "aspect");
  const double w = 1.6 / aspect;  // 1.6 m long slivers
  SceneBuilder b("slivers");
  BoxAssembly a;
  Room(b, a, NumberParameter(params, "reflectance"));
  b.AddMaterial("strip", {0.7, 0.7, 0.7}, {0, 0, 0});
  // A shelf as thin as its length over `aspect`, strips laid side by side on the floor, and
  // a rail standing on the floor: faces 1.6 m by 1.6 m / aspect.
  a.Box("shelf", Box(0.2, 1.8, 1.2, 1.5, 1.0, 1.0 + w), "strip");
  for (int i = 0; i < 4; ++i)
    a.Inlay("floor-strip" + std::to_string(i), 2, +1, 0, 0.2, 1.8, 0.3 + i * w, 0.3 + (i + 1) * w,
            "strip");
  a.Box("rail", Box(0.2, 1.8, 0.6, 0.6 + w, 0, 0.3), "strip");
  return Finish(std::move(b), a, params);
}

Scene TinyEmitters(const SceneParameters& params) {
  const int n = IntParameter(params, "n", 2, 200);
  SceneBuilder b("tiny-emitters");
  BoxAssembly a;
  const double rho = NumberParameter(params, "reflectance");
  b.AddMaterial("wall", {rho, rho, rho}, {0, 0, 0});
  b.AddMaterial("tiny", {0.5, 0.5, 0.5}, {1, 1, 1});
  a.Room(Box(0, kRoom, 0, kRoom, 0, kRoom), "wall", "wall", "wall");
  // The ceiling as an n x n checkerboard of tiles, every other one emitting.
  const double t = kRoom / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a.Inlay("ceiling." + std::to_string(i) + "." + std::to_string(j), 2, -1, kRoom, i * t,
              (i + 1) * t, j * t, (j + 1) * t, (i + j) % 2 == 0 ? "tiny" : "wall");
  return Finish(std::move(b), a, params);
}

Scene Hairline(const SceneParameters& params) {
  const double gap = PositiveParameter(params, "gap") * kRoom;
  SceneBuilder b("hairline");
  BoxAssembly a;
  const double rho = NumberParameter(params, "reflectance");
  b.AddMaterial("wall", {rho, rho, rho}, {0, 0, 0});
  b.AddMaterial("table", {0.6, 0.6, 0.6}, {0, 0, 0});
  b.AddMaterial("glow", {0.5, 0.5, 0.5}, {10, 10, 10});
  a.Room(Box(0, kRoom, 0, kRoom, 0, kRoom), "wall", "wall", "wall");
  // A table, and a lamp floating `gap` above it, its lit underside facing the table top.
  a.Box("table", Box(0.5, 1.5, 0.5, 1.5, 0, 0.7), "table");
  a.Box("lamp", Box(0.75, 1.25, 0.75, 1.25, 0.7 + gap, 0.72 + gap), "table");
  a.Inlay("lamp.glow", 2, -1, 0.7 + gap, 0.75, 1.25, 0.75, 1.25, "glow");
  return Finish(std::move(b), a, params);
}

Scene FurnishedBox(const SceneParameters& params) {
  SceneBuilder b("furnished-box");
  BoxAssembly a;
  const double rho = NumberParameter(params, "reflectance");
  Room(b, a, rho);
  b.AddMaterial("wood", {rho, rho * 0.9, rho * 0.8}, {0, 0, 0});
  // A table on four legs, a chair with a back, a cabinet against the east wall and a shelf
  // on it: legs touch the floor and the table top, the back stands on the seat.
  a.Box("table.top", Box(0.4, 1.4, 0.6, 1.4, 0.7, 0.74), "wood");
  for (int i = 0; i < 4; ++i) {
    const double x = i % 2 == 0 ? 0.45 : 1.31, y = i / 2 == 0 ? 0.65 : 1.31;
    a.Box("table.leg" + std::to_string(i), Box(x, x + 0.04, y, y + 0.04, 0, 0.7), "wood");
  }
  a.Box("chair.seat", Box(0.6, 1.0, 0.1, 0.5, 0.42, 0.45), "wood");
  for (int i = 0; i < 4; ++i) {
    const double x = i % 2 == 0 ? 0.62 : 0.95, y = i / 2 == 0 ? 0.12 : 0.45;
    a.Box("chair.leg" + std::to_string(i), Box(x, x + 0.03, y, y + 0.03, 0, 0.42), "wood");
  }
  a.Box("chair.back", Box(0.6, 1.0, 0.1, 0.13, 0.45, 0.9), "wood");
  a.Box("cabinet", Box(1.5, kRoom, 0.2, 0.8, 0, 0.9), "wood");
  a.Box("cabinet.shelf", Box(1.6, kRoom, 0.3, 0.7, 0.9, 0.92), "wood");
  return Finish(std::move(b), a, params);
}

SceneParameter Scale() { return {"scale", "1", "every length multiplied by this (try 1e-3, 1e4)"}; }
SceneParameter Reflectance(const char* value) {
  return {"reflectance", value, "the walls' reflectance, in [0, 1)"};
}

}  // namespace

std::vector<BuiltinScene> HardCaseScenes() {
  std::vector<BuiltinScene> s = {
      {"touching-boxes", "closed room, three blocks touching each other and the floor",
       {Reflectance("0.5"), Scale()}, TouchingBoxes},
      {"coplanar-overlap",
       "closed room, a rug and a poster a hair above the floor and wall they overlap",
       {{"gap", "1e-6", "distance to the surface behind, relative to the room's 2 m"},
        Reflectance("0.5"), Scale()},
       CoplanarOverlap},
      {"slivers", "closed room with a thin shelf, floor strips and a rail: slivers",
       {{"aspect", "1e4", "length over width of the slivers"}, Reflectance("0.5"), Scale()},
       Slivers},
      {"tiny-emitters", "closed room whose ceiling is a checkerboard of n x n tiny emitting tiles",
       {{"n", "64", "tiles along each side (n^2 / 2 emitters)"}, Reflectance("0.5"), Scale()},
       TinyEmitters},
      {"hairline", "closed room, a lamp floating a hair's breadth above a table top",
       {{"gap", "1e-6", "lamp to table, relative to the room's 2 m"}, Reflectance("0.5"), Scale()},
       Hairline},
      {"furnished-box", "closed room of high reflectance with a table, a chair and a cabinet",
       {Reflectance("0.9"), Scale()}, FurnishedBox},
  };
  for (BuiltinScene& scene : s) scene.hard_case = true;
  return s;
}

}  // namespace hrad
