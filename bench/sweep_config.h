// A sweep configuration (`hrad sweep CONFIG.json`): parsed, defaults filled in, validated.
// Bad input throws SweepConfigError naming the JSON path of the bad field; nothing runs.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hrad {

// what(): "config.json:LINE:COL: /matrix/threads/2: expected a positive integer".
class SweepConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One matrix: every combination of its lists is a configuration (sweep_plan.h).
struct SweepMatrix {
  std::string pointer;                  // where it is in the config: "" or "/matrix/1"
  std::vector<std::string> scenes;      // as written: built-in specs or file paths
  std::vector<std::string> scene_args;  // what `hrad solve` gets (files made absolute)
  std::vector<nlohmann::json> solves;   // each {"order": …, "epsilon": …}, only keys given
  std::vector<std::string> variants;
  std::vector<int> threads;
  std::vector<std::string> lazy_copy, lures, arena, queue, scheduler, pin, batches;
  std::vector<int64_t> order_seed;
  std::vector<std::string> extra_args;  // passed to `hrad solve` as they are
  int repetitions = 1;
  double time_limit_seconds = 600;
  bool cachegrind = false;  // one more run of each configuration under cachegrind
  double cachegrind_time_limit_seconds = 3600;
};

struct SweepConfig {
  std::string source;  // the file name, for messages
  std::string description;
  std::vector<SweepMatrix> matrices;
  nlohmann::json normalized;  // every matrix with its defaults, for the hash
  std::string hash;           // of `normalized`: plan.json refuses a changed config
};

// Parses a config text. `base_dir` resolves relative scene files; `nproc` expands
// "1..nproc" thread lists. Throws SweepConfigError.
SweepConfig ParseSweepConfig(std::string_view text, const std::string& source,
                             const std::string& base_dir, int nproc);
SweepConfig LoadSweepConfig(const std::string& path, int nproc);

// Scheduler names a config may use.
bool KnownScheduler(const std::string& name);

// 64-bit FNV-1a as 16 hex digits: stable ids and hashes for plan files.
std::string HashHex(std::string_view bytes);

}  // namespace hrad
