// Option names and validation.
#include "solver/options.h"

#include <cmath>

namespace hrad {

const char* OracleName(OracleKind kind) {
  return kind == OracleKind::kPower ? "power" : "kernel";
}

bool ParseOracle(const std::string& name, OracleKind* kind) {
  if (name == "kernel") *kind = OracleKind::kKernel;
  else if (name == "power") *kind = OracleKind::kPower;
  else return false;
  return true;
}

const char* VisibilityDrawsName(bool fresh) { return fresh ? "fresh" : "frozen"; }

bool ParseVisibilityDraws(const std::string& name, bool* fresh) {
  if (name == "frozen") *fresh = false;
  else if (name == "fresh") *fresh = true;
  else return false;
  return true;
}

std::string SolveOptions::Validate() const {
  if (order < 1 || order > 3) return "order must be 1, 2 or 3, got " + std::to_string(order);
  if (!(std::isfinite(epsilon) && epsilon > 0))
    return "epsilon must be a positive number, got " + std::to_string(epsilon);
  if (!(std::isfinite(min_area) && min_area > 0 && min_area <= 1))
    return "min-area must be in (0, 1], got " + std::to_string(min_area);
  if (!(std::isfinite(convergence) && convergence >= 0 && convergence < 1))
    return "convergence must be in [0, 1), got " + std::to_string(convergence);
  if (max_elements < 1) return "max-elements must be positive";
  if (max_shots < 1) return "max-shots must be positive";
  if (!(std::isfinite(receiver_detail) && receiver_detail >= 0 && receiver_detail <= 1))
    return "receiver-detail must be in [0, 1], got " + std::to_string(receiver_detail);
  if (sibling_share != kSiblingShareByOrder &&
      !(std::isfinite(sibling_share) && sibling_share >= 0 && sibling_share <= 100))
    return "sibling-share must be in [0, 100] (or -1: by the order), got " +
           std::to_string(sibling_share);
  if (order_seed < 0) return "order-seed must be 0 or positive, got " + std::to_string(order_seed);
  if (visibility_seed < 0)
    return "visibility-seed must be 0 or positive, got " + std::to_string(visibility_seed);
  return "";
}

}  // namespace hrad
