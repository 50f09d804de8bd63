// Cache-hit rates simulated by `valgrind --tool=cachegrind --cache-sim=yes`, with the
// host's cache sizes from hwloc, for machines without hardware counters. Always labelled
// simulated.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace hrad {

struct CachegrindSetup {
  bool available = false;
  std::string valgrind;                 // its path
  std::string why;                      // when not available
  std::vector<std::string> cache_args;  // --I1=…, --D1=…, --LL=… (those hwloc knows)
  nlohmann::json caches;                // what was asked for, and where it came from
};

// valgrind from PATH; the host caches from hwloc.
CachegrindSetup FindCachegrind();

// valgrind … --cachegrind-out-file=OUT program args…
std::vector<std::string> CachegrindCommand(const CachegrindSetup& setup,
                                           const std::string& out_file,
                                           const std::vector<std::string>& program);

// The totals of a cachegrind.out file: {"simulated": true, "d1_hit_rate", "ll_hit_rate",
// "l1_or_ll_hit_rate", "i1_hit_rate", counts…}. Null with `why` when unreadable.
std::optional<nlohmann::json> ParseCachegrindOut(const std::string& path, std::string* why);

}  // namespace hrad
