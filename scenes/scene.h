// The scene model: plain data the solver reads, and the builder every loader validates through.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "scenes/vec3.h"

namespace hrad {

// Where a piece of user input came from; line/column 0 mean "unknown".
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;

  std::string ToString() const;  // "file:line:col", "file:line" or "file"
};

// Bad user input. what() is "file:line:col: message"; the CLI maps it to exit status 2.
class SceneError : public std::runtime_error {
 public:
  SceneError(const SourceLoc& loc, const std::string& message);
  const SourceLoc& loc() const { return loc_; }
  const std::string& message() const { return message_; }

 private:
  SourceLoc loc_;
  std::string message_;
};

// x for messages: by default the shortest text that reads back as x ("1.2", as the user
// wrote it, not "1.2000000000000002"); else rounded to `significant_digits`.
std::string FormatNumber(double x, int significant_digits = 0);

// Where a part of the item being added came from: `part` is its key in the scene JSON
// ("name", "vertices", "reflectance", ...; "" for the whole item) and `index` the element
// within it (a vertex, a channel) or -1. Lets an error point at the offending value.
using PartLocator = std::function<SourceLoc(std::string_view part, int index)>;

struct Material {
  std::string name;
  Rgb reflectance{0, 0, 0};  // in [0, 1) per channel
  Rgb emission{0, 0, 0};     // exitance, W/m^2, >= 0
};

enum class Shape : uint8_t { kTriangle = 3, kParallelogram = 4 };

// A planar piece the solver meshes: corner 0 plus two edge vectors. A parallelogram spans
// origin + s*edge_u + t*edge_v for (s, t) in [0,1]^2, a triangle the same with s + t <= 1.
// Corners are counter-clockwise seen from the front, so the normal is edge_u x edge_v.
struct Patch {
  Shape shape = Shape::kParallelogram;
  int32_t surface = -1;  // index into Scene::surfaces
  Vec3 origin;
  Vec3 edge_u;
  Vec3 edge_v;

  Vec3 Point(double s, double t) const { return origin + edge_u * s + edge_v * t; }
  Vec3 Normal() const { return Normalize(Cross(edge_u, edge_v)); }
  double Area() const {
    const double a = Length(Cross(edge_u, edge_v));
    return shape == Shape::kTriangle ? 0.5 * a : a;
  }
  int CornerCount() const { return shape == Shape::kTriangle ? 3 : 4; }
  // Corners in counter-clockwise order; the fourth is unused for triangles.
  std::array<Vec3, 4> Corners() const {
    if (shape == Shape::kTriangle) return {origin, origin + edge_u, origin + edge_v, origin + edge_v};
    return {origin, origin + edge_u, origin + edge_u + edge_v, origin + edge_v};
  }
};

// One input polygon as the user gave it, meshed as one or more patches.
struct Surface {
  std::string name;
  int32_t material = -1;       // index into Scene::materials
  std::vector<Vec3> vertices;  // as given (after validation)
  int32_t first_patch = 0;     // patches [first_patch, first_patch + patch_count)
  int32_t patch_count = 0;
  SourceLoc loc;
};

struct PointLight {
  std::string name;
  Vec3 position;
  Rgb power{0, 0, 0};  // W, emitted isotropically
};

struct Camera {
  Vec3 position;
  Vec3 look_at;
  Vec3 up{0, 1, 0};
  double fov_degrees = 40.0;  // vertical field of view
};

// Something a loader repaired or skipped. `kind` is one of a few fixed words ("non-planar",
// "degenerate", "gamut", ...: the README lists them), so repairs can be counted by kind.
struct SceneWarning {
  std::string kind;
  std::string message;  // "file:line:col: what was done"
};

// How many warnings of each kind, in kind order.
std::map<std::string, size_t> CountWarnings(const std::vector<SceneWarning>& warnings);

struct Scene {
  std::string name;
  std::vector<Material> materials;
  std::vector<Surface> surfaces;
  std::vector<Patch> patches;
  std::vector<PointLight> point_lights;
  std::optional<Camera> camera;
  // What was repaired or skipped while loading and building it, one entry each.
  std::vector<SceneWarning> warnings;

  Bounds3 Bounds() const;     // of every patch corner and point light
  double TotalArea() const;   // sum of patch areas
  int EmitterCount() const;   // surfaces with non-zero emission
  const Material& MaterialOf(const Patch& p) const { return materials[surfaces[p.surface].material]; }
};

// Validates and assembles a Scene. Every loader and generator goes through it, so every
// source of geometry gets the same checks and the same messages. Each Add* throws
// SceneError naming `loc`, the item and the problem.
class SceneBuilder {
 public:
  explicit SceneBuilder(std::string scene_name);

  // Reflectance in [0, 1), emission >= 0, all finite; names unique.
  int AddMaterial(const std::string& name, const Rgb& reflectance, const Rgb& emission,
                  const SourceLoc& loc = {});
  bool HasMaterial(const std::string& name) const;
  // Planar (relative tolerance), non-zero area, finite, at least 3 vertices, unique name,
  // known material. A 4-vertex parallelogram stays one patch; every other polygon (convex or
  // not, as long as it is simple) is split into triangles.
  int AddSurface(const std::string& name, const std::string& material,
                 const std::vector<Vec3>& vertices, const SourceLoc& loc = {});
  // A surface already cut into triangles (indices into `vertices`, counter-clockwise seen
  // from the front; they need not be coplanar): each triangle non-degenerate and finite,
  // unique name, known material. For faces a loader repaired (scenes/face_repair.h).
  int AddTriangulatedSurface(const std::string& name, const std::string& material,
                             const std::vector<Vec3>& vertices,
                             const std::vector<std::array<int, 3>>& triangles,
                             const SourceLoc& loc);
  // Finite position, power >= 0 and finite, unique name.
  void AddPointLight(const std::string& name, const Vec3& position, const Rgb& power,
                     const SourceLoc& loc = {});
  void SetCamera(const Camera& camera, const SourceLoc& loc = {});

  // The same, with errors located at the offending part rather than the whole item.
  int AddMaterial(const std::string& name, const Rgb& reflectance, const Rgb& emission,
                  const PartLocator& where);
  int AddSurface(const std::string& name, const std::string& material,
                 const std::vector<Vec3>& vertices, const PartLocator& where);
  void AddPointLight(const std::string& name, const Vec3& position, const Rgb& power,
                     const PartLocator& where);
  // Finite position, look_at and up; look_at away from position; up not along the view;
  // fov in (0, 180) degrees.
  void SetCamera(const Camera& camera, const PartLocator& where);

  // Throws if the scene has no surfaces. Lifts coplanar overlapping surfaces apart (decals),
  // with a warning each.
  Scene Build(const SourceLoc& loc = {}) &&;

  // Records a repair (kind as in SceneWarning) for the scene's warnings.
  void Warn(const SourceLoc& at, const std::string& kind, const std::string& message);

 private:
  Scene scene_;
  // Name -> index, for lookups and duplicate checks (which cite the first definition).
  struct Defined {
    int32_t index;
    SourceLoc loc;
  };
  std::unordered_map<std::string, Defined> materials_by_name_, surfaces_by_name_, lights_by_name_;
};

}  // namespace hrad
