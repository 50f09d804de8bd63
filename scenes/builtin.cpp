// The built-in scene registry and its spec strings.
//
// Spec grammar (what `hrad solve SCENE` accepts when SCENE is not a file):
//   spec  := name [ ":" param { "," param } ]
//   param := key "=" value
// e.g. "cornell", "parallel-plates:distance=0.5,width=2". Spaces around names, keys and
// values are ignored. Every key must be one of the scene's documented parameters, at most
// once; the others take their defaults. Values are numbers unless a parameter says
// otherwise.
#include "scenes/builtin.h"

#include <charconv>
#include <cmath>
#include <set>
#include <string_view>

#include "scenes/office_scenes.h"

namespace hrad {
namespace {

std::string Trim(std::string_view s) {
  const size_t begin = s.find_first_not_of(" \t");
  if (begin == std::string_view::npos) return {};
  return std::string(s.substr(begin, s.find_last_not_of(" \t") - begin + 1));
}

std::string NameOf(const std::string& spec) {
  return Trim(std::string_view(spec).substr(0, spec.find(':')));
}

template <typename List, typename Name>
std::string Join(const List& items, Name name) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + name(item);
  return out;
}

}  // namespace

const std::vector<BuiltinScene>& BuiltinScenes() {
  static const std::vector<BuiltinScene> scenes = [] {
    std::vector<BuiltinScene> all = {CornellBoxScene()};
    for (BuiltinScene& s : ExactAnswerScenes()) all.push_back(std::move(s));
    for (BuiltinScene& s : HardCaseScenes()) all.push_back(std::move(s));
    for (BuiltinScene& s : OfficeScenes()) all.push_back(std::move(s));
    return all;
  }();
  return scenes;
}

const BuiltinScene* FindBuiltinScene(const std::string& name) {
  for (const BuiltinScene& s : BuiltinScenes()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool IsBuiltinSceneSpec(const std::string& spec) {
  return FindBuiltinScene(NameOf(spec)) != nullptr;
}

namespace {

const BuiltinScene& SceneOfSpec(const std::string& spec) {
  const std::string name = NameOf(spec);
  const BuiltinScene* scene = FindBuiltinScene(name);
  if (scene == nullptr) {
    throw SceneError(SourceLoc{spec},
                     "unknown built-in scene '" + name + "' (built-ins: " +
                         Join(BuiltinScenes(), [](const BuiltinScene& s) { return s.name; }) + ")");
  }
  return *scene;
}

}  // namespace

SceneParameters BuiltinSceneParameters(const std::string& spec) {
  const SourceLoc loc{spec};
  const BuiltinScene& scene = SceneOfSpec(spec);
  const std::string name = scene.name;
  SceneParameters params;
  for (const SceneParameter& p : scene.parameters) params[p.name] = p.default_value;
  const size_t colon = spec.find(':');
  if (colon != std::string::npos) {
    const std::string accepted =
        scene.parameters.empty()
            ? "it takes none"
            : "parameters: " +
                  Join(scene.parameters, [](const SceneParameter& p) { return p.name; });
    std::set<std::string> given;
    std::string_view rest = std::string_view(spec).substr(colon + 1);
    for (;;) {
      const size_t comma = rest.find(',');
      const std::string item = Trim(rest.substr(0, comma));
      const size_t eq = item.find('=');
      const std::string key = Trim(std::string_view(item).substr(0, eq));
      if (eq == std::string::npos || key.empty()) {
        throw SceneError(loc, "expected key=value after '" + name + ":', got '" + item + "'");
      }
      if (params.count(key) == 0) {
        throw SceneError(loc, "unknown parameter '" + key + "' for built-in scene '" + name +
                                  "' (" + accepted + ")");
      }
      if (!given.insert(key).second) throw SceneError(loc, "parameter '" + key + "' given twice");
      params[key] = Trim(std::string_view(item).substr(eq + 1));
      if (params[key].empty()) throw SceneError(loc, "parameter '" + key + "' has no value");
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return params;
}

Scene MakeBuiltinScene(const std::string& spec) {
  const SourceLoc loc{spec};
  const BuiltinScene& scene = SceneOfSpec(spec);
  const SceneParameters params = BuiltinSceneParameters(spec);
  try {
    Scene s = scene.make(params);
    s.name = Trim(spec);
    return s;
  } catch (const SceneError& e) {
    throw SceneError(loc, e.message());  // the spec is where the problem came from
  }
}

std::vector<ExactRadiosity> BuiltinExactAnswers(const std::string& spec) {
  const BuiltinScene& scene = SceneOfSpec(spec);
  if (!scene.exact) return {};
  const SceneParameters params = BuiltinSceneParameters(spec);
  try {
    return scene.exact(params);
  } catch (const SceneError& e) {
    throw SceneError(SourceLoc{spec}, e.message());
  }
}

double NumberParameter(const SceneParameters& params, const std::string& name) {
  const auto it = params.find(name);
  if (it == params.end()) throw SceneError({}, "missing parameter '" + name + "'");
  std::string_view text = it->second;
  if (!text.empty() && text[0] == '+') text.remove_prefix(1);
  double value = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(value)) {
    throw SceneError({}, "parameter '" + name + "' must be a number, got '" + it->second + "'");
  }
  return value;
}

int IntParameter(const SceneParameters& params, const std::string& name, int lo, int hi) {
  const double value = NumberParameter(params, name);
  if (value != std::floor(value) || value < lo || value > hi) {
    throw SceneError({}, "parameter '" + name + "' must be an integer in [" + std::to_string(lo) +
                             ", " + std::to_string(hi) + "], got " + FormatNumber(value));
  }
  return static_cast<int>(value);
}

double PositiveParameter(const SceneParameters& params, const std::string& name) {
  const double value = NumberParameter(params, name);
  if (!(value > 0)) {
    throw SceneError({}, "parameter '" + name + "' must be > 0, got " + FormatNumber(value));
  }
  return value;
}

}  // namespace hrad
