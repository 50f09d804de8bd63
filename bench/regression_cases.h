// The fixed regression set (`bench/regression/cases.json`): which solves and micro kernels
// the regression check measures, and the rules it judges them by. Parsed and validated;
// bad input throws RegressionCasesError naming file:line:column and the JSON path.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hrad {

class RegressionCasesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CaseKind {
  kSequential,  // counters (exact), instructions under cachegrind, normalised time
  kParallel,    // invariants against its sequential case, counters reported, speed-up
  kMicro,       // one Google Benchmark kernel at a fixed iteration count, instructions
};

struct RegressionCase {
  std::string name;
  std::string what;  // one line: what it covers
  CaseKind kind = CaseKind::kSequential;
  std::string scene;                    // as written
  std::string scene_arg;                // what `hrad solve` gets (files made absolute)
  std::vector<std::string> solve_args;  // after the scene: --order 1 --epsilon 1e-2 …
  std::string variant = "sequential";
  int threads = 1;
  std::string against;     // kParallel: the sequential case with the same scene and args
  std::string micro;       // kMicro: the benchmark's name (a regex anchored by the check)
  bool cachegrind = true;  // kSequential: also measure instructions
  // kSequential: `--order-seed` values solved once each (untimed). A parallel case that
  // shoots in another order is held to the element counts of these reorderings too.
  std::vector<int> order_seeds;
};

// Judging rules, stated in the cases file so that the baseline and the report carry them.
struct RegressionRules {
  double energy_relative = 1e-9;        // counters: energy equal to this share of the emitted
  double instruction_threshold = 0.02;  // fail when instructions grow beyond this share
  double miss_threshold = 0.10;         // simulated D1 and LL misses (ASLR moves them more)
  double time_ratio = 1.5;              // normalised time and speed-up: fail beyond this ratio
  double parallel_energy = 1e-3;        // energy gained by a parallel run beyond sequential's
  double parallel_answer = 0.01;        // power-weighted answer deviation from sequential
  double parallel_elements = 0.01;      // element count's share off sequential's (or off the
                                        // range of its order seeds' counts)
};

struct RegressionCases {
  std::string source;
  std::string description;
  int repetitions = 3;  // native timed runs per case (interleaved rounds)
  double time_limit_seconds = 300;
  RegressionRules rules;
  std::vector<RegressionCase> cases;

  const RegressionCase* Find(std::string_view name) const;
};

// `base_dir` resolves relative scene files.
RegressionCases ParseRegressionCases(std::string_view text, const std::string& source,
                                     const std::string& base_dir);
RegressionCases LoadRegressionCases(const std::string& path);

}  // namespace hrad
