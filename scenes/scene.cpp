// Scene helpers and SceneBuilder, the one place where user geometry and materials are checked.
#include "scenes/scene.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "scenes/coplanar_overlaps.h"
#include "scenes/polygon.h"

namespace hrad {

std::string SourceLoc::ToString() const {
  if (line <= 0) return file;
  // Appends rather than operator+, which trips GCC 12's -Wrestrict false positive.
  std::string s = file.empty() ? "<input>" : file;
  s.append(":").append(std::to_string(line));
  if (column > 0) s.append(":").append(std::to_string(column));
  return s;
}

namespace {

std::string Located(const SourceLoc& loc, const std::string& message) {
  const std::string where = loc.ToString();
  return where.empty() ? message : where + ": " + message;
}

constexpr const char* kChannel[3] = {"red", "green", "blue"};

std::string FormatVec3(const Vec3& v) {
  return "(" + FormatNumber(v.x) + ", " + FormatNumber(v.y) + ", " + FormatNumber(v.z) + ")";
}

PartLocator Everywhere(const SourceLoc& loc) {
  return [loc](std::string_view, int) { return loc; };
}

// Throws if `name` is empty or already defined; `kind` is "material", "surface", ...
template <typename NameMap>
void CheckName(const NameMap& defined, const char* kind, const std::string& name,
               const SourceLoc& loc) {
  if (name.empty()) throw SceneError(loc, std::string(kind) + " name must not be empty");
  const auto it = defined.find(name);
  if (it == defined.end()) return;
  const std::string first = it->second.loc.ToString();
  throw SceneError(loc, std::string(kind) + " '" + name + "': duplicate name" +
                            (first.empty() ? "" : " (first defined at " + first + ")"));
}

void CheckFinite(const Vec3& v, const std::string& what, const SourceLoc& loc) {
  if (!IsFinite(v)) throw SceneError(loc, what + " is not finite " + FormatVec3(v));
}

}  // namespace

SceneError::SceneError(const SourceLoc& loc, const std::string& message)
    : std::runtime_error(Located(loc, message)), loc_(loc), message_(message) {}

std::string FormatNumber(double x, int significant_digits) {
  char buffer[64];
  const auto result = significant_digits > 0
                          ? std::to_chars(buffer, buffer + sizeof buffer, x,
                                          std::chars_format::general, significant_digits)
                          : std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, result.ptr);
}

// --- Scene -----------------------------------------------------------------------------

Bounds3 Scene::Bounds() const {
  Bounds3 b;
  for (const Patch& p : patches) {
    for (const Vec3& c : p.Corners()) b.Add(c);
  }
  for (const PointLight& l : point_lights) b.Add(l.position);
  return b;
}

double Scene::TotalArea() const {
  double area = 0;
  for (const Patch& p : patches) area += p.Area();
  return area;
}

int Scene::EmitterCount() const {
  int count = 0;
  for (const Surface& s : surfaces) count += MaxComponent(materials[s.material].emission) > 0;
  return count;
}

std::map<std::string, size_t> CountWarnings(const std::vector<SceneWarning>& warnings) {
  std::map<std::string, size_t> counts;
  for (const SceneWarning& w : warnings) ++counts[w.kind];
  return counts;
}

// --- SceneBuilder --------------------------------------------------------------------

SceneBuilder::SceneBuilder(std::string scene_name) { scene_.name = std::move(scene_name); }

int SceneBuilder::AddMaterial(const std::string& name, const Rgb& reflectance, const Rgb& emission,
                              const SourceLoc& loc) {
  return AddMaterial(name, reflectance, emission, Everywhere(loc));
}

int SceneBuilder::AddMaterial(const std::string& name, const Rgb& reflectance, const Rgb& emission,
                              const PartLocator& where) {
  const SourceLoc loc = where("name", -1);
  CheckName(materials_by_name_, "material", name, loc);
  const std::string label = "material '" + name + "': ";
  for (int c = 0; c < 3; ++c) {
    if (!(reflectance[c] >= 0 && reflectance[c] < 1)) {  // also rejects NaN
      throw SceneError(where("reflectance", c), label + "reflectance must be in [0, 1), got " +
                                                    FormatNumber(reflectance[c]) + " (" +
                                                    kChannel[c] + ")");
    }
    if (!(emission[c] >= 0 && std::isfinite(emission[c]))) {
      throw SceneError(where("emission", c), label + "emission must be finite and >= 0, got " +
                                                 FormatNumber(emission[c]) + " (" + kChannel[c] +
                                                 ")");
    }
  }
  const auto index = static_cast<int32_t>(scene_.materials.size());
  scene_.materials.push_back({name, reflectance, emission});
  materials_by_name_.emplace(name, Defined{index, loc});
  return index;
}

bool SceneBuilder::HasMaterial(const std::string& name) const {
  return materials_by_name_.count(name) > 0;
}

int SceneBuilder::AddSurface(const std::string& name, const std::string& material,
                             const std::vector<Vec3>& vertices, const SourceLoc& loc) {
  return AddSurface(name, material, vertices, Everywhere(loc));
}

int SceneBuilder::AddSurface(const std::string& name, const std::string& material,
                             const std::vector<Vec3>& vertices, const PartLocator& where) {
  CheckName(surfaces_by_name_, "surface", name, where("name", -1));
  const std::string label = "surface '" + name + "': ";
  const auto m = materials_by_name_.find(material);
  if (m == materials_by_name_.end()) {
    throw SceneError(where("material", -1), label + "unknown material '" + material + "'");
  }
  if (const auto issue = CheckPolygon(vertices)) {
    throw SceneError(where("vertices", issue->vertex), label + issue->message);
  }

  const auto index = static_cast<int32_t>(scene_.surfaces.size());
  const auto first_patch = static_cast<int32_t>(scene_.patches.size());
  if (IsParallelogram(vertices)) {
    scene_.patches.push_back({Shape::kParallelogram, index, vertices[0], vertices[1] - vertices[0],
                              vertices[3] - vertices[0]});
  } else {
    const auto triangles = Triangulate(vertices);
    if (triangles.empty()) {
      throw SceneError(where("vertices", -1),
                       label + "could not be split into triangles (numerically degenerate)");
    }
    for (const auto& t : triangles) {
      const Vec3& o = vertices[t[0]];
      scene_.patches.push_back(
          {Shape::kTriangle, index, o, vertices[t[1]] - o, vertices[t[2]] - o});
    }
  }
  const SourceLoc loc = where("", -1);
  scene_.surfaces.push_back({name, m->second.index, vertices, first_patch,
                             static_cast<int32_t>(scene_.patches.size()) - first_patch, loc});
  surfaces_by_name_.emplace(name, Defined{index, loc});
  return index;
}

int SceneBuilder::AddTriangulatedSurface(const std::string& name, const std::string& material,
                                         const std::vector<Vec3>& vertices,
                                         const std::vector<std::array<int, 3>>& triangles,
                                         const SourceLoc& loc) {
  CheckName(surfaces_by_name_, "surface", name, loc);
  const std::string label = "surface '" + name + "': ";
  const auto m = materials_by_name_.find(material);
  if (m == materials_by_name_.end()) {
    throw SceneError(loc, label + "unknown material '" + material + "'");
  }
  if (triangles.empty()) throw SceneError(loc, label + "has no triangles");
  const auto index = static_cast<int32_t>(scene_.surfaces.size());
  const auto first_patch = static_cast<int32_t>(scene_.patches.size());
  const int n = static_cast<int>(vertices.size());
  for (size_t k = 0; k < triangles.size(); ++k) {
    const auto& t = triangles[k];
    if (t[0] < 0 || t[0] >= n || t[1] < 0 || t[1] >= n || t[2] < 0 || t[2] >= n) {
      throw std::logic_error(label + "triangle index out of range");
    }
    const std::vector<Vec3> corners{vertices[t[0]], vertices[t[1]], vertices[t[2]]};
    if (const auto issue = CheckPolygon(corners)) {
      scene_.patches.resize(first_patch);
      throw SceneError(loc, label + "triangle " + std::to_string(k) + ": " + issue->message);
    }
    scene_.patches.push_back(
        {Shape::kTriangle, index, corners[0], corners[1] - corners[0], corners[2] - corners[0]});
  }
  scene_.surfaces.push_back({name, m->second.index, vertices, first_patch,
                             static_cast<int32_t>(scene_.patches.size()) - first_patch, loc});
  surfaces_by_name_.emplace(name, Defined{index, loc});
  return index;
}

void SceneBuilder::Warn(const SourceLoc& at, const std::string& kind, const std::string& message) {
  const std::string where = at.ToString();
  scene_.warnings.push_back({kind, where.empty() ? message : where + ": " + message});
}

void SceneBuilder::AddPointLight(const std::string& name, const Vec3& position, const Rgb& power,
                                 const SourceLoc& loc) {
  AddPointLight(name, position, power, Everywhere(loc));
}

void SceneBuilder::AddPointLight(const std::string& name, const Vec3& position, const Rgb& power,
                                 const PartLocator& where) {
  const SourceLoc loc = where("name", -1);
  CheckName(lights_by_name_, "point light", name, loc);
  const std::string label = "point light '" + name + "'";
  CheckFinite(position, label + ": position", where("position", -1));
  for (int c = 0; c < 3; ++c) {
    if (!(power[c] >= 0 && std::isfinite(power[c]))) {
      throw SceneError(where("power", c), label + ": power must be finite and >= 0, got " +
                                              FormatNumber(power[c]) + " (" + kChannel[c] + ")");
    }
  }
  const auto index = static_cast<int32_t>(scene_.point_lights.size());
  scene_.point_lights.push_back({name, position, power});
  lights_by_name_.emplace(name, Defined{index, loc});
}

void SceneBuilder::SetCamera(const Camera& camera, const SourceLoc& loc) {
  SetCamera(camera, Everywhere(loc));
}

void SceneBuilder::SetCamera(const Camera& camera, const PartLocator& where) {
  CheckFinite(camera.position, "camera: position", where("position", -1));
  CheckFinite(camera.look_at, "camera: look_at", where("look_at", -1));
  CheckFinite(camera.up, "camera: up", where("up", -1));
  const Vec3 view = camera.look_at - camera.position;
  const double scale = std::fmax(Length(camera.position), Length(camera.look_at));
  if (!(Length(view) > 1e-12 * scale)) {
    throw SceneError(where("look_at", -1), "camera: look_at must differ from position");
  }
  if (!(Length(Cross(Normalize(view), camera.up)) > 1e-9 * Length(camera.up))) {
    throw SceneError(where("up", -1), "camera: up " + FormatVec3(camera.up) +
                                          " must be non-zero and not along the view direction");
  }
  if (!(camera.fov_degrees > 0 && camera.fov_degrees < 180)) {
    throw SceneError(where("fov", -1), "camera: fov must be in (0, 180) degrees, got " +
                                           FormatNumber(camera.fov_degrees));
  }
  scene_.camera = camera;
}

Scene SceneBuilder::Build(const SourceLoc& loc) && {
  if (scene_.surfaces.empty()) throw SceneError(loc, "scene '" + scene_.name + "' has no surfaces");
  LiftCoplanarOverlaps(scene_, &scene_.warnings);
  return std::move(scene_);
}

}  // namespace hrad
