// The office scenes: storeys stacked at the storey pitch, every storey from its own stream
// of the seed.
#include "scenes/office_scenes.h"

#include "scenes/office_layout.h"
#include "scenes/office_storey.h"

namespace hrad {

Scene MakeOfficeScene(const OfficeParams& p, bool building, OfficeGeometry* geometry) {
  SceneBuilder builder(building ? "office-building" : "office-floor");
  OfficeSink sink(builder, geometry);
  const OfficeRng root(p.seed);
  const int storeys = building ? p.floors : 1;
  const bool stairwell = building && p.stairs;
  int next_item = 0;
  std::optional<Camera> camera;
  for (int k = 0; k < storeys; ++k) {
    const OfficeRng storey_rng = root.Fork(k);
    const double z0 = k * p.StoreyPitch();
    const FloorPlan plan = MakeFloorPlan(p, z0, stairwell, storey_rng.Fork(0));
    const std::optional<Camera> view =
        EmitStorey(sink, p, plan, {k, storeys, z0}, storey_rng.Fork(1), &next_item);
    if (!camera) camera = view;
  }
  if (camera) builder.SetCamera(*camera);
  return std::move(builder).Build();
}

namespace {

Scene OfficeFloor(const SceneParameters& params) {
  return MakeOfficeScene(ParseOfficeParams(params, false), false);
}

Scene OfficeBuilding(const SceneParameters& params) {
  return MakeOfficeScene(ParseOfficeParams(params, true), true);
}

// One furnished office of a small generated floor, cut out with its own light; its door
// opens onto nothing.
Scene OfficeRoom(const SceneParameters&) {
  SceneParameters small = {{"rooms", "1"},        {"furnished", "1"}, {"clutter", "0"},
                           {"bay", "2.6"},        {"depth", "3.2"},   {"tile", "100"},
                           {"floor_tile", "100"}, {"panel", "100"}};
  for (const SceneParameter& p : OfficeFloorParameters()) small.emplace(p.name, p.default_value);
  const Scene floor = MakeOfficeScene(ParseOfficeParams(small, false), false);
  const std::string prefix = "s0.office1.";
  SceneBuilder sb("office-room");
  for (const Material& m : floor.materials) sb.AddMaterial(m.name, m.reflectance, m.emission);
  Bounds3 kept;
  for (const Surface& f : floor.surfaces) {
    if (f.name.compare(0, prefix.size(), prefix) != 0) continue;
    sb.AddSurface(f.name, floor.materials[f.material].name, f.vertices);
    for (const Vec3& v : f.vertices) kept.Add(v);
  }
  // Just inside the door (south wall, east half), looking across the desk.
  const Vec3 size = kept.Extent();
  Camera camera;
  camera.position = {kept.lo.x + 0.7 * size.x, kept.lo.y + 0.5, kept.lo.z + 1.6};
  camera.look_at = {kept.lo.x + 0.45 * size.x, kept.lo.y + 0.75 * size.y, kept.lo.z + 0.6};
  camera.up = {0, 0, 1};
  camera.fov_degrees = 70;
  sb.SetCamera(camera);
  return std::move(sb).Build();
}

}  // namespace

std::vector<BuiltinScene> OfficeScenes() {
  return {
      {"office-floor",
       "a Soda-Hall-like floor: offices, labs and a lecture room off corridors, walls with door "
       "jambs, tiled floors and ceilings, flush ceiling lights; about 8,500 surfaces and 52 "
       "emitters by default, about 100,000 furnished; camera in an office",
       OfficeFloorParameters(), OfficeFloor},
      {"office-building",
       "office-floor storeys stacked on closed slabs, with a stairwell; 3 furnished floors "
       "by default (about 320,000 surfaces)",
       OfficeBuildingParameters(), OfficeBuilding},
      {"office-room",
       "one furnished office cut from a small office-floor: desk with drawers, chair, "
       "bookcases, filing cabinet, whiteboard, one ceiling light; 388 surfaces, many touching "
       "faces and centimetre gaps; its door opens onto nothing",
       {},
       OfficeRoom},
  };
}

}  // namespace hrad
