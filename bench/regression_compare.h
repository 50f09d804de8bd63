// The regression check's rules: a measurement (regression_measure.h) against a baseline,
// signal by signal, with a verdict for each, and the Markdown report of them.
//
// - Work counters of sequential cases must equal the baseline's exactly (energy to
//   rules.energy_relative of the emitted power), on any machine: they do not move.
// - Instructions (and simulated D1 and LL misses) under cachegrind fail beyond
//   rules.instruction_threshold (rules.miss_threshold) above the baseline, when the
//   baseline's toolchain and machine class are this one's; else they are reported only.
// - Normalised wall time and 2-thread speed-up fail only beyond rules.time_ratio, and only
//   against a baseline of the same machine class; else reported.
// - Parallel cases are judged by invariants against their sequential case in the same
//   measurement (energy, answer, elements); their counters are reported, never compared.
// - A baseline case the measurement lacks fails (missing); a case the baseline lacks is
//   reported as new.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/regression_cases.h"

namespace hrad {

enum class Verdict { kOk, kFail, kReported, kNew };

struct RegressionRow {
  std::string case_name, signal, baseline, now, change;
  Verdict verdict = Verdict::kOk;
  std::string note;  // why reported only, what moved
};

struct RegressionReport {
  bool same_machine = false, same_toolchain = false;
  std::vector<RegressionRow> rows;
  std::vector<std::string> notes;

  int Failures() const;
  std::vector<std::string> FailedCases() const;  // each once, in row order
};

// `now` and `baseline` are MeasureRegression documents; `rules` are the cases file's.
RegressionReport CompareRegression(const nlohmann::json& baseline, const nlohmann::json& now,
                                   const RegressionRules& rules);

// The report as Markdown: the machines, the table (case, signal, baseline, now, change,
// verdict) and one line of outcome.
std::string RegressionMarkdown(const RegressionReport& report, const nlohmann::json& baseline,
                               const nlohmann::json& now);

const char* VerdictName(Verdict v);

}  // namespace hrad
