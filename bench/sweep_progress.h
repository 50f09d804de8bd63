// The sweep's progress on stderr: a bar with the ETA on a terminal (redrawn in place), one
// line per run otherwise (and one every `heartbeat` while a run goes on: a 40-minute run is
// not silent in a log), nothing with -q. The ETA sums, over the runs still to go, the
// mean time of their configuration's finished runs (else of every finished run); runs
// under cachegrind, the mean of finished ones, else 40 times that.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/sweep_plan.h"

namespace hrad {

class SweepProgress {
 public:
  // `pending`: the plan's runs still to do, in order.
  SweepProgress(const SweepPlan& plan, std::vector<int> pending, bool quiet, FILE* out = stderr,
                std::chrono::steady_clock::duration heartbeat = std::chrono::minutes(5));
  ~SweepProgress();

  void Start(int run);  // index into plan.runs
  void Tick();          // while a run goes: redraws at most 4 times a second
  void Finish(int run, bool ok, double seconds, const std::string& what);
  void Note(const std::string& line);  // a line of its own, the bar redrawn under it
  void Done();

  // Seconds still to go, estimated; NaN before any run has finished.
  double EtaSeconds() const;

 private:
  void Draw();
  void Clear();

  const SweepPlan& plan_;
  std::vector<int> pending_;  // plan.runs indices not finished yet
  bool quiet_, tty_;
  FILE* out_;
  int done_ = 0, failed_ = 0, total_ = 0;
  int current_ = -1;
  std::chrono::steady_clock::duration heartbeat_;
  std::chrono::steady_clock::time_point current_start_, last_draw_;
  std::vector<double> sum_by_setting_;
  std::vector<int> count_by_setting_;
  double sum_all_ = 0, cachegrind_sum_ = 0;
  int count_all_ = 0, cachegrind_count_ = 0;
  static constexpr double kCachegrindSlowdown = 40;
  bool drawn_ = false;
};

// "1h02m", "3m05s", "12s".
std::string FormatDuration(double seconds);

}  // namespace hrad
