// How far one result's answer is from a reference's, surface by surface, as
// analysis/compare_surfaces.py computes it.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace hrad {

struct AnswerDeviation {
  int channels = 0;                     // surface channels with radiosity in the reference
  int beyond_tolerance = 0;             // of those, off by more than the tolerance
  double worst = 0;                     // largest |B - B_ref| / B_ref over those channels
  double worst_at_1_percent_power = 0;  // the same over surfaces with >= 1 % of the power
  double power_weighted_mean = 0;       // sum A |B - B_ref| / sum A B_ref, the worst channel

  nlohmann::json ToJson() const;
};

// Null with `why` set when the results cannot be compared (no surfaces, other scene,
// other surfaces).
std::optional<AnswerDeviation> CompareAnswers(const nlohmann::json& reference,
                                              const nlohmann::json& other, std::string* why,
                                              double tolerance = 0.01);

}  // namespace hrad
