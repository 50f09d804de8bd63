// Per-surface relative deviation (compare_surfaces.py's compare()).
#include "bench/answer_deviation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace hrad {

nlohmann::json AnswerDeviation::ToJson() const {
  return {{"channels", channels},
          {"beyond_1_percent", beyond_tolerance},
          {"worst", worst},
          {"worst_at_1_percent_power", worst_at_1_percent_power},
          {"power_weighted_mean", power_weighted_mean}};
}

std::optional<AnswerDeviation> CompareAnswers(const nlohmann::json& reference,
                                              const nlohmann::json& other, std::string* why,
                                              double tolerance) {
  static const nlohmann::json kNone = nlohmann::json::array();
  const nlohmann::json& ref_s = reference.contains("surfaces") ? reference["surfaces"] : kNone;
  const nlohmann::json& oth_s = other.contains("surfaces") ? other["surfaces"] : kNone;
  if (!ref_s.is_array() || !oth_s.is_array() || ref_s.empty() || oth_s.empty()) {
    *why = "no per-surface results";
    return std::nullopt;
  }
  const nlohmann::json::json_pointer scene_name("/scene/name");
  if (reference.value(scene_name, "") != other.value(scene_name, "")) {
    *why = "different scenes";
    return std::nullopt;
  }
  std::unordered_map<std::string, const nlohmann::json*> by_name;
  for (const auto& s : oth_s) by_name[s.value("name", "")] = &s;
  if (by_name.size() != ref_s.size()) {
    *why = "different surfaces";
    return std::nullopt;
  }
  std::array<double, 3> total{}, weighted{};
  for (const auto& s : ref_s)
    for (int c = 0; c < 3; ++c)
      total[c] += s["area"].get<double>() * s["radiosity"][c].get<double>();
  AnswerDeviation d;
  for (const auto& s : ref_s) {
    const auto it = by_name.find(s.value("name", ""));
    if (it == by_name.end()) {
      *why = "different surfaces";
      return std::nullopt;
    }
    const double area = s["area"].get<double>();
    for (int c = 0; c < 3; ++c) {
      const double want = s["radiosity"][c].get<double>();
      const double have = (*it->second)["radiosity"][c].get<double>();
      weighted[c] += area * std::abs(have - want);
      if (want > 0) {
        const double dev = std::abs(have - want) / want;
        ++d.channels;
        if (dev > tolerance) ++d.beyond_tolerance;
        d.worst = std::max(d.worst, dev);
        if (area * want / total[c] >= 0.01)
          d.worst_at_1_percent_power = std::max(d.worst_at_1_percent_power, dev);
      }
    }
  }
  for (int c = 0; c < 3; ++c)
    if (total[c] > 0)
      d.power_weighted_mean = std::max(d.power_weighted_mean, weighted[c] / total[c]);
  return d;
}

}  // namespace hrad
