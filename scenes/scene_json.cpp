// Scene JSON reader: a strict schema, every error located at the offending value.
#include "scenes/scene_json.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "scenes/json_locator.h"
#include "scenes/scene_text.h"

namespace hrad {
namespace {

using Json = nlohmann::ordered_json;  // keeps materials in file order
using Keys = std::initializer_list<std::string_view>;

// A value being read, for messages: "'<key>' of <owner> must be <expected>".
struct Field {
  std::string key, owner, expected;
};

class SceneReader {
 public:
  SceneReader(const JsonLocator& locator, const std::string& file)
      : locator_(locator), file_(file) {}

  Scene Read(const Json& root, const std::string& default_name) {
    if (!root.is_object()) throw SceneError(At(""), "a scene must be a JSON object");
    CheckKeys(root, "", "at the top level of the scene",
              {"name", "materials", "surfaces", "point_lights", "camera"});
    std::string name = default_name;
    if (const auto it = root.find("name"); it != root.end()) {
      name = String(*it, "/name", {"name", "the scene", "a string"});
    }
    SceneBuilder builder(name);
    if (const auto it = root.find("materials"); it != root.end()) ReadMaterials(*it, builder);
    ReadSurfaces(Required(root, "", "scene", "surfaces"), builder);
    if (const auto it = root.find("point_lights"); it != root.end()) ReadLights(*it, builder);
    if (const auto it = root.find("camera"); it != root.end()) ReadCamera(*it, builder);
    return std::move(builder).Build(At("/surfaces"));
  }

 private:
  SourceLoc Loc(JsonLocator::Position p) const { return {file_, p.line, p.column}; }
  SourceLoc At(std::string_view pointer) const { return Loc(locator_.ValueAt(pointer)); }
  SourceLoc KeyAt(std::string_view pointer) const { return Loc(locator_.KeyAt(pointer)); }

  // Locates the parts of the item at `pointer` for SceneBuilder; `keyed` items (materials)
  // are named by their key rather than by a "name" member.
  PartLocator Parts(const std::string& pointer, bool keyed = false) const {
    return [this, pointer, keyed](std::string_view part, int index) {
      if (part.empty() || (keyed && part == "name")) return keyed ? KeyAt(pointer) : At(pointer);
      std::string p = JsonPointerChild(pointer, part);
      if (index >= 0) p = JsonPointerChild(p, static_cast<size_t>(index));
      return At(p);
    };
  }

  [[noreturn]] void WrongType(const std::string& pointer, const Field& f) const {
    throw SceneError(At(pointer), "'" + f.key + "' of " + f.owner + " must be " + f.expected);
  }

  // Rejects repeated keys and keys outside `allowed`; `where` places the object in messages.
  void CheckKeys(const Json& object, const std::string& pointer, const std::string& where,
                 Keys allowed) const {
    for (const auto& d : locator_.duplicates()) {
      if (d.object == pointer) {
        throw SceneError(Loc(locator_.AtOffset(d.offset)),
                         "duplicate key '" + d.key + "' " + where);
      }
    }
    for (auto it = object.begin(); it != object.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
      std::string expected;
      for (const std::string_view k : allowed)
        expected += (expected.empty() ? "" : ", ") + std::string(k);
      throw SceneError(KeyAt(JsonPointerChild(pointer, it.key())),
                       "unknown key '" + it.key() + "' " + where + " (expected " + expected + ")");
    }
  }

  const Json& Required(const Json& object, const std::string& pointer, const std::string& owner,
                       const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) {
      throw SceneError(At(pointer), owner + ": missing required key '" + key + "'");
    }
    return *it;
  }

  std::string String(const Json& v, const std::string& pointer, const Field& f) const {
    if (!v.is_string()) WrongType(pointer, f);
    return v.get<std::string>();
  }

  double Number(const Json& v, const std::string& pointer, const Field& f) const {
    if (v.is_number()) return v.get<double>();
    if (const auto* o = locator_.OverflowAt(pointer)) {
      throw SceneError(At(pointer),
                       f.owner + ": '" + f.key + "' holds " +
                           std::string(locator_.text().substr(o->begin, o->end - o->begin)) +
                           ", which is not a finite number (too large for a double)");
    }
    WrongType(pointer, f);
  }

  std::array<double, 3> Triple(const Json& v, const std::string& pointer, const Field& f) const {
    if (!v.is_array() || v.size() != 3) WrongType(pointer, f);
    std::array<double, 3> out;
    for (size_t i = 0; i < 3; ++i) out[i] = Number(v[i], JsonPointerChild(pointer, i), f);
    return out;
  }

  Vec3 Point(const Json& v, const std::string& pointer, const Field& f) const {
    const auto t = Triple(v, pointer, f);
    return {t[0], t[1], t[2]};
  }

  void ReadMaterials(const Json& materials, SceneBuilder& builder) const {
    if (!materials.is_object()) {
      throw SceneError(At("/materials"),
                       "'materials' must be an object mapping material names to materials");
    }
    for (const auto& d : locator_.duplicates()) {
      if (d.object == "/materials") {
        throw SceneError(Loc(locator_.AtOffset(d.offset)),
                         "material '" + d.key + "': duplicate name (first defined at " +
                             KeyAt(JsonPointerChild("/materials", d.key)).ToString() + ")");
      }
    }
    for (auto it = materials.begin(); it != materials.end(); ++it) {
      const std::string pointer = JsonPointerChild("/materials", it.key());
      const std::string owner = "material '" + it.key() + "'";
      const Json& m = it.value();
      if (!m.is_object()) {
        throw SceneError(At(pointer),
                         owner + " must be an object with 'reflectance' and/or 'emission'");
      }
      CheckKeys(m, pointer, "in " + owner, {"reflectance", "emission"});
      Rgb reflectance{0, 0, 0}, emission{0, 0, 0};
      const std::string rgb = "an array of 3 numbers [r, g, b]";
      if (const auto r = m.find("reflectance"); r != m.end()) {
        reflectance = Triple(*r, pointer + "/reflectance", {"reflectance", owner, rgb});
      }
      if (const auto e = m.find("emission"); e != m.end()) {
        emission = Triple(*e, pointer + "/emission", {"emission", owner, rgb});
      }
      builder.AddMaterial(it.key(), reflectance, emission, Parts(pointer, /*keyed=*/true));
    }
  }

  void ReadSurfaces(const Json& surfaces, SceneBuilder& builder) const {
    if (!surfaces.is_array()) {
      throw SceneError(At("/surfaces"), "'surfaces' must be an array of surface objects");
    }
    for (size_t i = 0; i < surfaces.size(); ++i) {
      const std::string pointer = JsonPointerChild("/surfaces", i);
      const Json& s = surfaces[i];
      if (!s.is_object()) {
        throw SceneError(At(pointer), "surface #" + std::to_string(i) +
                                          " must be an object with 'name', 'material' and "
                                          "'vertices'");
      }
      const auto name_it = s.find("name");
      const std::string owner = name_it != s.end() && name_it->is_string()
                                    ? "surface '" + name_it->get<std::string>() + "'"
                                    : "surface #" + std::to_string(i);
      CheckKeys(s, pointer, "in " + owner, {"name", "material", "vertices"});
      const std::string name = String(Required(s, pointer, owner, "name"), pointer + "/name",
                                      {"name", owner, "a string"});
      const std::string material = String(Required(s, pointer, owner, "material"),
                                          pointer + "/material", {"material", owner, "a string"});
      const Json& v = Required(s, pointer, owner, "vertices");
      const Field f{"vertices", owner, "an array of [x, y, z] numbers"};
      if (!v.is_array()) WrongType(pointer + "/vertices", f);
      std::vector<Vec3> vertices;
      vertices.reserve(v.size());
      for (size_t k = 0; k < v.size(); ++k) {
        vertices.push_back(Point(v[k], JsonPointerChild(pointer + "/vertices", k), f));
      }
      builder.AddSurface(name, material, vertices, Parts(pointer));
    }
  }

  void ReadLights(const Json& lights, SceneBuilder& builder) const {
    if (!lights.is_array()) {
      throw SceneError(At("/point_lights"), "'point_lights' must be an array of light objects");
    }
    for (size_t i = 0; i < lights.size(); ++i) {
      const std::string pointer = JsonPointerChild("/point_lights", i);
      const Json& l = lights[i];
      if (!l.is_object()) {
        throw SceneError(At(pointer), "point light #" + std::to_string(i) +
                                          " must be an object with 'name', 'position' and "
                                          "'power'");
      }
      const auto name_it = l.find("name");
      const std::string owner = name_it != l.end() && name_it->is_string()
                                    ? "point light '" + name_it->get<std::string>() + "'"
                                    : "point light #" + std::to_string(i);
      CheckKeys(l, pointer, "in " + owner, {"name", "position", "power"});
      const std::string name = String(Required(l, pointer, owner, "name"), pointer + "/name",
                                      {"name", owner, "a string"});
      const Vec3 position = Point(Required(l, pointer, owner, "position"), pointer + "/position",
                                  {"position", owner, "an array of 3 numbers [x, y, z]"});
      const auto power = Triple(Required(l, pointer, owner, "power"), pointer + "/power",
                                {"power", owner, "an array of 3 numbers [r, g, b] (W)"});
      builder.AddPointLight(name, position, power, Parts(pointer));
    }
  }

  void ReadCamera(const Json& camera, SceneBuilder& builder) const {
    const std::string pointer = "/camera";
    if (!camera.is_object()) {
      throw SceneError(At(pointer), "'camera' must be an object with 'position' and 'look_at'");
    }
    CheckKeys(camera, pointer, "in the camera", {"position", "look_at", "up", "fov"});
    const std::string xyz = "an array of 3 numbers [x, y, z]";
    Camera c;
    c.position = Point(Required(camera, pointer, "camera", "position"), pointer + "/position",
                       {"position", "the camera", xyz});
    c.look_at = Point(Required(camera, pointer, "camera", "look_at"), pointer + "/look_at",
                      {"look_at", "the camera", xyz});
    if (const auto it = camera.find("up"); it != camera.end()) {
      c.up = Point(*it, pointer + "/up", {"up", "the camera", xyz});
    }
    if (const auto it = camera.find("fov"); it != camera.end()) {
      c.fov_degrees = Number(*it, pointer + "/fov", {"fov", "the camera", "a number (degrees)"});
    }
    builder.SetCamera(c, Parts(pointer));
  }

  const JsonLocator& locator_;
  std::string file_;
};

// nlohmann's message without its "[json.exception...] parse error at line 1, column 2: ".
std::string ParseErrorDetail(const std::string& what) {
  const size_t column = what.find("column ");
  const size_t colon = column == std::string::npos ? column : what.find(": ", column);
  return colon == std::string::npos ? what : what.substr(colon + 2);
}

}  // namespace

Scene ParseSceneJson(const std::string& text, const std::string& filename) {
  const JsonLocator locator(text);
  // nlohmann refuses numbers that overflow a double without saying where: blank them to a
  // null of the same length (keeping byte offsets) and let the reader report them in context.
  std::string patched = text;
  for (const auto& o : locator.overflows()) {
    const size_t n = o.end - o.begin;
    if (n >= 4) patched.replace(o.begin, n, "null" + std::string(n - 4, ' '));
  }
  Json root;
  try {
    root = Json::parse(patched);
  } catch (const Json::parse_error& e) {
    const auto p = locator.AtOffset(e.byte > 0 ? e.byte - 1 : 0);
    throw SceneError({filename, p.line, p.column}, "invalid JSON: " + ParseErrorDetail(e.what()));
  } catch (const Json::exception& e) {
    throw SceneError({filename}, std::string("invalid JSON: ") + e.what());
  }
  std::string name = std::filesystem::path(filename).stem().string();
  return SceneReader(locator, filename).Read(root, name.empty() ? "scene" : name);
}

Scene LoadSceneJson(const std::string& path) {
  return ParseSceneJson(ReadSceneText(path, "scene file", {path}), path);
}

}  // namespace hrad
