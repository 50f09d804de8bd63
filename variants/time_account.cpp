// The time account of a run.
#include "variants/time_account.h"

#include <algorithm>

namespace hrad {

uint64_t TimeAccount::Accounted() const {
  uint64_t sum = setup + startup + idle_task + final_barrier + wrap_up;
  for (uint64_t p : phases) sum += p;
  for (uint64_t w : lock_wait) sum += w;
  return sum;
}

double TimeAccount::UnaccountedShare() const {
  const double total = ThreadWallCycles();
  return total > 0 ? (total - static_cast<double>(Accounted())) / total : 0.0;
}

TimeAccount AccountTime(const VariantStats& stats, double cycles_per_second) {
  TimeAccount a;
  a.threads = static_cast<int>(stats.workers.size());
  a.wall_seconds = stats.solve.wall_seconds;
  a.cycles_per_second = cycles_per_second;
  if (stats.workers.empty()) return a;
  uint64_t first_start = stats.workers[0].start_cycles, last_stop = stats.workers[0].stop_cycles;
  for (const WorkerCounters& w : stats.workers) {
    first_start = std::min(first_start, w.start_cycles);
    last_stop = std::max(last_stop, w.stop_cycles);
  }
  const auto span = [](uint64_t from, uint64_t to) { return to > from ? to - from : 0; };
  const uint64_t p = static_cast<uint64_t>(a.threads);
  a.setup = p * span(stats.begin_cycles, first_start);
  a.wrap_up = p * span(last_stop, stats.end_cycles);
  for (const WorkerCounters& w : stats.workers) {
    a.startup += span(first_start, w.start_cycles);
    for (int k = 0; k < kPhases; ++k) a.phases[k] += w.phase_cycles[k];
    for (int k = 0; k < kLockClasses; ++k) a.lock_wait[k] += w.locks[k].wait_cycles;
    a.idle_task += w.idle_task_cycles;
    a.final_barrier += span(w.stop_cycles, last_stop);
  }
  return a;
}

}  // namespace hrad
