// Measuring the regression set: native timed runs (counters, wall), sequential runs under
// cachegrind (instructions and simulated misses), micro kernels at fixed iteration counts,
// and the calibration kernel between runs. The result is the document a baseline stores.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/cachegrind.h"
#include "bench/regression_cases.h"

namespace hrad {

// The cache geometry every regression run simulates, whatever the host: instruction and
// miss counts then compare across machines with the same toolchain.
inline const std::vector<std::string> kRegressionCacheArgs = {"--I1=32768,8,64", "--D1=32768,8,64",
                                                              "--LL=1048576,16,64"};

struct RegressionSetup {
  std::string hrad;   // the binary whose solves are measured (default: this one)
  std::string micro;  // hrad_micro; "" when it is not built (micro cases then fail)
  CachegrindSetup cachegrind;
  bool instructions = true;       // false: skip every cachegrind run (reported as skipped)
  std::string work_dir;           // for the runs' JSON and cachegrind files
  std::string micro_json;         // where the native micro-suite JSON goes ("" : not run)
  std::vector<std::string> only;  // case names; empty: all
  bool quiet = false;
};

// {"machine": {"class", …}, "toolchain": {…}} of this host and build.
nlohmann::json RegressionMachine(const RegressionSetup& setup);

// Runs every case (in rounds, calibrating before each timed run) and returns
// {"hrad_version", "date", "machine", "toolchain", "rules", "repetitions", "calibration",
//  "cases": {name: {...}}}. A case that fails to run carries "error" and no signals.
nlohmann::json MeasureRegression(const RegressionCases& cases, const RegressionSetup& setup);

// A parallel run's element count off its sequential case's, as a share of that count: 0
// within the range that count and its order seeds' counts span, else the distance to the
// nearer end of it.
double ElementsOffShare(double elements, double sequential,
                        const std::vector<double>& seed_elements);

// The work counters the check compares exactly, from one `hrad solve` result JSON:
// scene size, elements, leaves, links, transfers, element pairs, subdivisions, rays,
// shots, and the energy account per channel.
nlohmann::json WorkCounters(const nlohmann::json& result);

}  // namespace hrad
