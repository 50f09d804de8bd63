// The time account of a run (variants/time_account.h) as the result JSON's "accounting"
// and as the table `hrad solve -v` prints.
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>

#include "variants/time_account.h"

namespace hrad {

// Seconds summed over the workers per bucket, P x wall, and the unaccounted share.
nlohmann::json TimeAccountJson(const TimeAccount& a);

// One line per bucket that is not empty: seconds summed over the workers, share of P x wall.
void PrintTimeAccount(std::FILE* out, const TimeAccount& a);

}  // namespace hrad
