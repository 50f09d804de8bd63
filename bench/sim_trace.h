// What `hrad simulate`'s workload and calibration both read from a trace (internal to bench/):
// each worker's own clock, the events per worker, and every lock's exclusive hold.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "bench/trace_file.h"

namespace hrad {

// A trace that cannot be simulated: exit 2 with its message.
struct SimTraceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A worker's own clock: raw TSC less every wait before it (lock waits [request, acquired),
// idle waits, the barrier; merged, since a relock's wait lies inside an idle one).
class OwnClock {
 public:
  OwnClock(const TraceEvent* ev, size_t n) {
    std::vector<std::pair<uint64_t, uint64_t>> cut;
    for (size_t i = 0; i < n; ++i) {
      const TraceEvent& e = ev[i];
      if (e.kind == TraceKind::kLock && e.mid > e.start) cut.push_back({e.start, e.mid});
      if ((e.kind == TraceKind::kIdle || e.kind == TraceKind::kBarrier) && e.end > e.start)
        cut.push_back({e.start, e.end});
    }
    std::sort(cut.begin(), cut.end());
    for (const auto& c : cut) {
      if (!merged_.empty() && c.first <= merged_.back().second)
        merged_.back().second = std::max(merged_.back().second, c.second);
      else
        merged_.push_back(c);
    }
    before_.assign(merged_.size() + 1, 0);  // cut cycles before interval i
    for (size_t i = 0; i < merged_.size(); ++i)
      before_[i + 1] = before_[i] + (merged_[i].second - merged_[i].first);
  }
  uint64_t operator()(uint64_t t) const {
    const size_t i = std::upper_bound(merged_.begin(), merged_.end(),
                                      std::pair<uint64_t, uint64_t>(t, ~uint64_t{0})) -
                     merged_.begin();  // intervals starting at or before t
    if (i == 0) return t;
    const auto& m = merged_[i - 1];
    return t >= m.second ? t - before_[i] : m.first - before_[i - 1];
  }

 private:
  std::vector<std::pair<uint64_t, uint64_t>> merged_;
  std::vector<uint64_t> before_;
};

// The header's events per worker, checked against the events (throws SimTraceError).
std::vector<uint64_t> EventsPerWorker(const Trace& trace);

// Each lock event of one worker's `n` with its exclusive hold and the gap after its release
// to the worker's next recorded step, both on the worker's own clock (its waits cut out).
// Exclusive: less the sections nested in it, each with the gap after its release (a
// receiver's section holds the sorted list's, whose slow-down and futex wake are the
// list's, counted there).
void ExclusiveHolds(const TraceEvent* ev, size_t n,
                    const std::function<void(const TraceEvent&, uint64_t hold, uint64_t after)>& visit);

// The element level's take: per worker, from the end of a whole transfer to the start of
// the next whole transfer when only phases (its receiver's push/pull) are recorded between
// (no idle, lock or split transfer), gaps past 1e6 cycles left out. Adds their sum and count.
void TakeGaps(const TraceEvent* ev, size_t n, double* sum, int64_t* count);

}  // namespace hrad
