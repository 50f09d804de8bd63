// The registry of built-in scenes, chosen by a spec such as "furnace:reflectance=0.8".
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "scenes/scene.h"

namespace hrad {

struct SceneParameter {
  std::string name, default_value, description;
};

// Parameter name -> value text.
using SceneParameters = std::map<std::string, std::string>;

// A surface's exact area-averaged radiosity (W/m^2, every channel), known to `error`.
struct ExactRadiosity {
  std::string surface;
  double radiosity = 0;
  double error = 0;  // absolute bound of the reference's own error
};

struct BuiltinScene {
  std::string name, description;
  std::vector<SceneParameter> parameters;
  // Gets every documented parameter, the defaults filled in.
  std::function<Scene(const SceneParameters&)> make;
  // Scenes with exact answers: the surfaces they are known for (same parameters). Empty
  // where none is known.
  std::function<std::vector<ExactRadiosity>(const SceneParameters&)> exact = {};
  bool hard_case = false;  // listed among the hard cases (hrad scenes)
};

// Every built-in scene, in the order `hrad scenes` lists them.
const std::vector<BuiltinScene>& BuiltinScenes();
// The built-in scene of that name, or null.
const BuiltinScene* FindBuiltinScene(const std::string& name);
// "name" or "name:key=value,key=value" where name is a built-in (the parameters unchecked).
bool IsBuiltinSceneSpec(const std::string& spec);
// SceneError, its loc.file the spec, on an unknown name or parameter, a bad value, or
// anything SceneBuilder rejects. The scene is named by the spec.
Scene MakeBuiltinScene(const std::string& spec);

// The parameters of a spec for a built-in, the defaults filled in (SceneError as
// MakeBuiltinScene).
SceneParameters BuiltinSceneParameters(const std::string& spec);
// The exact answers of a built-in spec (empty if it has none).
std::vector<ExactRadiosity> BuiltinExactAnswers(const std::string& spec);

// For scene families: a parameter's value as a finite number, or SceneError naming it.
double NumberParameter(const SceneParameters& params, const std::string& name);
// The same, and > 0.
double PositiveParameter(const SceneParameters& params, const std::string& name);
// The same, and an integer in [lo, hi].
int IntParameter(const SceneParameters& params, const std::string& name, int lo, int hi);

// The families, one file each.
std::vector<BuiltinScene> ExactAnswerScenes();  // exact_scenes.cpp: plates, occluders, furnace
std::vector<BuiltinScene> HardCaseScenes();     // hard_scenes.cpp: what must stay stable
BuiltinScene CornellBoxScene();                 // cornell.cpp

}  // namespace hrad
