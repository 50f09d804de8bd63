// `hrad stress N`: randomized stress of the parallel variants. N random solves (variant,
// mechanisms, scheduler where there are several, 2-16 threads, a random small generated
// scene and seed), each a child `hrad solve` under a watchdog, each checked: finished,
// converged, no energy gained, and on the fixed mesh (epsilon 1) the sequential solver's
// elements and answer. A failure prints the exact command that reproduces it.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace hrad {

struct StressArgs {
  int runs = 100;
  uint64_t seed = 1;
  double timeout = 120;  // seconds per solve: past it, a hang
  std::string out;       // folder for the runs' JSON (default: a temporary one, removed)
  std::string json;      // the summary
  std::string hrad;      // the hrad to stress (default: this one)
  bool quiet = false;
};

CLI::App* AddStressCommand(CLI::App& app, StressArgs* args);
// Exit status: 0 every run passed, 3 some failed (each printed with its command), 2 bad
// usage, 1 an internal failure.
int RunStressCommand(const StressArgs& args);

}  // namespace hrad
