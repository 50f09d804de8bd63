// `hrad simulate TRACE --threads 1,2,…,64 [--variant V] [--queue Q] [--scheduler S]
// [--lures on|off] [--calibrate TRACE2] [--handoff-cycles N] --json OUT`: a traced run
// replayed on P virtual processors (simulate.h), every result labelled simulated, with the
// traced run's own measured time and lock waits beside the simulation at its thread count.
// The machine's costs of sharing (lock handoff, cache-line migration per lock class) come
// from TRACE2 (a trace on 2 or more threads), or from TRACE itself when it has 2 or more.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace hrad {

struct SimulateArgs {
  std::string trace;
  std::vector<int> threads{1, 2, 4, 8, 16, 32, 64};
  std::string variant, queue, scheduler, lures;  // empty: the trace's
  std::string calibrate;          // a multi-thread trace measuring the machine's sharing costs
  int64_t handoff_cycles = -1;    // -1: the calibration's
  std::string json;
  bool quiet = false;
};

CLI::App* AddSimulateCommand(CLI::App& app, SimulateArgs* args);
// Throws std::invalid_argument for bad usage or a trace that cannot be simulated (exit 2).
int RunSimulateCommand(const SimulateArgs& args);

}  // namespace hrad
