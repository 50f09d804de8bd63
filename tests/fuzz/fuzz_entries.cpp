// The fuzz targets' bodies: each input through one reader, its own errors swallowed.
#include "tests/fuzz/fuzz_entries.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "bench/sweep_config.h"
#include "scenes/builtin.h"
#include "scenes/mgf_loader.h"
#include "scenes/obj_loader.h"
#include "scenes/scene_json.h"

namespace hrad::fuzz {
namespace {

namespace fs = std::filesystem;

// A folder of this process's own for the files an input becomes.
const fs::path& Scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("hrad-fuzz-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `input` as `first`, split at a line `marker`: what follows goes to `second`.
void WriteSplit(std::string_view input, std::string_view marker, const fs::path& first,
                const fs::path& second) {
  const std::string line = "\n" + std::string(marker) + "\n";
  const size_t at = input.find(line);
  std::ofstream(first, std::ios::binary | std::ios::trunc)
      << input.substr(0, at == std::string_view::npos ? input.size() : at);
  std::ofstream(second, std::ios::binary | std::ios::trunc)
      << (at == std::string_view::npos ? std::string_view() : input.substr(at + line.size()));
}

}  // namespace

void SceneJson(std::string_view input) {
  try {
    ParseSceneJson(std::string(input), "fuzz.json");
  } catch (const SceneError&) {
  }
}

void Obj(std::string_view input) {
  const fs::path obj = Scratch() / "fuzz.obj";
  WriteSplit(input, "#MTL", obj, Scratch() / "fuzz.mtl");
  try {
    LoadSceneObj(obj.string());
  } catch (const SceneError&) {
  }
}

void Mgf(std::string_view input) {
  const fs::path mgf = Scratch() / "fuzz.mgf";
  WriteSplit(input, "#INCLUDE", mgf, Scratch() / "inc.mgf");
  try {
    // Lower copy bounds than a user's (MgfLimits): the corpus fills with nested arrays, and
    // at the defaults the target ran at 36 executions a second.
    LoadSceneMgf(mgf.string(), MgfLimits{1000, 1000000, 50000});
  } catch (const SceneError&) {
  }
}

void SceneParameters(std::string_view input) {
  const std::string spec(input);
  try {
    const auto params = BuiltinSceneParameters(spec);
    for (const auto& [name, value] : params) NumberParameter(params, name);
  } catch (const SceneError&) {
  }
}

void SweepConfig(std::string_view input) {
  try {
    ParseSweepConfig(input, "fuzz.json", Scratch().string(), 2);
  } catch (const SweepConfigError&) {
  } catch (const SceneError&) {
  }
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {{"scene_json", SceneJson},
                                              {"obj", Obj},
                                              {"mgf", Mgf},
                                              {"scene_parameters", SceneParameters},
                                              {"sweep_config", SweepConfig}};
  return targets;
}

}  // namespace hrad::fuzz
