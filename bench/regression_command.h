// `hrad regress CASES.json --out DIR --baseline FILE`: the regression check's command line.
// Measures the fixed regression set, compares it with a baseline under the stated rules
// (regression_compare.h), prints the Markdown report and writes it; rewrites the baseline
// (with a reason) and appends to the history when asked.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace hrad {

struct RegressArgs {
  std::string cases, out, baseline, write_baseline, reason, history, commit, commit_date, subject;
  std::string hrad, micro;
  std::vector<std::string> only;
  bool no_instructions = false, no_micro = false, quiet = false;
};

CLI::App* AddRegressCommand(CLI::App& app, RegressArgs* args);
// Exit status: 0 passed (or a baseline written), 3 the check failed, 2 bad input or usage,
// 1 an internal failure.
int RunRegressCommand(const RegressArgs& args);

}  // namespace hrad
