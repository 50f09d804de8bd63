// What each fuzz target does with one input, shared by the libFuzzer targets
// (tests/fuzz/fuzz_*.cpp, `scripts/fuzz`) and by the normal suite, which replays every input
// a fuzzer ever crashed on (tests/fuzz_inputs_test.cpp). Bad input must end in the loader's
// own error (SceneError, SweepConfigError); anything else (another exception, a crash, a
// sanitizer report, a hang) is a finding.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace hrad::fuzz {

// The scene JSON parser on the text.
void SceneJson(std::string_view input);
// The OBJ loader: the text up to a line "#MTL" is fuzz.obj, the rest fuzz.mtl beside it.
void Obj(std::string_view input);
// The MGF loader: the text up to a line "#INCLUDE" is fuzz.mgf, the rest inc.mgf beside it.
void Mgf(std::string_view input);
// The built-in scene parameter parser on the text as a spec ("name:key=value,...") and
// every parameter read as a number, as the generators read them.
void SceneParameters(std::string_view input);
// The sweep config parser on the text.
void SweepConfig(std::string_view input);

struct Target {
  const char* name;
  void (*run)(std::string_view);
};
// Every target, by the name scripts/fuzz and the corpus folders use.
const std::vector<Target>& Targets();

}  // namespace hrad::fuzz
