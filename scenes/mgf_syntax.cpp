// Checked reading of MGF entity arguments.
#include "scenes/mgf_syntax.h"

#include <cmath>

#include "scenes/scene_text.h"

namespace hrad::mgf {

[[noreturn]] void Fail(const Entity& e, size_t k, const std::string& message) {
  throw SceneError(e.At(k), std::string(e.keyword()) + ": " + message);
}

void ExpectArgs(const Entity& e, size_t min, size_t max, const std::string& usage) {
  if (e.argc() >= min && e.argc() <= max) return;
  Fail(e, 0,
       "wrong number of arguments: got " + std::to_string(e.argc()) + ", expected '" + usage + "'");
}

double Number(const Entity& e, size_t k) {
  const auto x = ParseNumber(e.words[k].text);
  if (!x) Fail(e, k, "'" + e.Arg(k) + "' is not a number");
  if (!std::isfinite(*x)) Fail(e, k, "'" + e.Arg(k) + "' is not a finite number");
  return *x;
}

Vec3 Point(const Entity& e, size_t first) {
  return {Number(e, first), Number(e, first + 1), Number(e, first + 2)};
}

}  // namespace hrad::mgf
