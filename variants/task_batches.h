// The transfer level's task batches (variants/task_manager.h): how many consecutive transfers
// one visit to the task manager takes. Shared by the task manager and by `hrad simulate`'s
// model of it (bench/simulate.cpp), so both decide by the same rule.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hrad {

// A visit costs at most 1/grain of the work it takes; the default grain
// (VariantOptions::task_batch_grain, `--batch-grain`). The measured cost of a visit is its
// own cycles in the task manager; what it costs the transfers around it (the lock's and the
// queue's lines moving between the cores) is not in it. At 20, the furnished floor's
// scheduling was still 6 % of threads x wall; at 100, 3.3 %, and the run 4.5 % faster (README,
// "Task batches").
inline constexpr double kTaskBatchGrain = 100;
// The largest batch.
inline constexpr int kMaxTaskBatch = 256;

// The moving averages the rule reads (a worker's visit cost, the transfers' mean cost), in
// the run and in its simulation alike: a step of 1/8 towards each sample; the first is taken.
inline double MovingCost(double average, double sample) {
  return average > 0 ? average + (sample - average) / 8 : sample;
}

// The batch for a queue of `queued` transfers on `workers` workers, when a visit costs
// `visit_cycles` and a transfer `transfer_cycles` on average (0: not measured yet): enough
// transfers that the visit is a grain of their work, at most half a fair share of what is
// queued (guided self-scheduling: a shot's last transfers still spread over the workers), at
// least one.
inline int TaskBatchSize(size_t queued, int workers, double visit_cycles, double transfer_cycles,
                         double grain_share = kTaskBatchGrain) {
  if (queued <= 1 || !(visit_cycles > 0) || !(transfer_cycles > 0)) return 1;
  const double grain = std::ceil(grain_share * visit_cycles / transfer_cycles);
  const size_t fair = queued / (2 * static_cast<size_t>(std::max(1, workers)));
  const double n = std::min({grain, static_cast<double>(fair), static_cast<double>(kMaxTaskBatch)});
  return n < 1 ? 1 : static_cast<int>(n);
}

}  // namespace hrad
