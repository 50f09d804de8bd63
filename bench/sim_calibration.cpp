// The calibration: see sim_calibration.h.
#include "bench/sim_calibration.h"

#include <algorithm>
#include <tuple>
#include <vector>

#include "bench/sim_trace.h"

namespace hrad {
namespace {

// The median handoff of the traced run's contended acquisitions: from the holder's release
// to the waiter's acquisition, on each mutex; and per class the mean own-clock hold after
// the same worker's and after another's.
struct LockHold {
  uint64_t start, mid, end, hold, after;  // after: the releaser's own-clock gap to its next step
  uint32_t mutex;
  uint16_t worker;
  uint8_t lock_class;
};

void Measure(std::vector<LockHold> holds, SimCalibration& c) {
  std::sort(holds.begin(), holds.end(), [](const LockHold& x, const LockHold& y) {
    return std::tie(x.lock_class, x.mutex, x.mid) < std::tie(y.lock_class, y.mutex, y.mid);
  });
  std::array<double, kLockClasses> same{}, other{}, woke{}, quiet{};
  std::array<int64_t, kLockClasses> woke_n{}, quiet_n{};
  std::vector<uint64_t> gaps;  // handoffs: a contended acquisition after the holder's release
  for (size_t i = 0; i < holds.size(); ++i) {
    const LockHold& h = holds[i];
    if (h.lock_class >= kLockClasses) continue;
    const bool next_same_mutex = i + 1 < holds.size() && holds[i + 1].lock_class == h.lock_class &&
                                 holds[i + 1].mutex == h.mutex;
    // Did this release wake a waiter (the next holder asked before it)?
    if (next_same_mutex && holds[i + 1].worker != h.worker && holds[i + 1].start < h.end)
      woke[h.lock_class] += static_cast<double>(h.after), ++woke_n[h.lock_class];
    else
      quiet[h.lock_class] += static_cast<double>(h.after), ++quiet_n[h.lock_class];
    if (i == 0) continue;
    const LockHold& prev = holds[i - 1];
    if (h.lock_class != prev.lock_class || h.mutex != prev.mutex) continue;
    if (h.mid > h.start && prev.end >= h.start && prev.end <= h.mid) {
      // The release that woke this waiter: the first on the mutex after its request, unless
      // a waiter ahead of it was served since (then that one's release). Holders between
      // that never waited barged in while it was waking.
      uint64_t waking = prev.end;
      for (size_t j = i; j-- > 0;) {
        const LockHold& k = holds[j];
        if (k.lock_class != h.lock_class || k.mutex != h.mutex || k.end < h.start) break;
        waking = k.end;
        if (k.mid > k.start) break;  // it waited: served ahead of this one
      }
      gaps.push_back(h.mid - waking);
    }
    if (h.worker == prev.worker)
      same[h.lock_class] += static_cast<double>(h.hold), ++c.same_count[h.lock_class];
    else
      other[h.lock_class] += static_cast<double>(h.hold), ++c.other_count[h.lock_class];
  }
  for (int k = 0; k < kLockClasses; ++k) {
    c.same_hold[k] = c.same_count[k] > 0 ? same[k] / c.same_count[k] : 0;
    c.other_hold[k] = c.other_count[k] > 0 ? other[k] / c.other_count[k] : 0;
    if (c.same_count[k] >= 20 && c.other_count[k] >= 20 && c.other_hold[k] > c.same_hold[k])
      c.migration_cycles[k] = static_cast<uint64_t>(c.other_hold[k] - c.same_hold[k]);
    c.woke_count[k] = woke_n[k];
    c.quiet_count[k] = quiet_n[k];
    c.after_wake[k] = woke_n[k] > 0 ? woke[k] / woke_n[k] : 0;
    c.after_quiet[k] = quiet_n[k] > 0 ? quiet[k] / quiet_n[k] : 0;
    if (woke_n[k] >= 20 && quiet_n[k] >= 20 && c.after_wake[k] > c.after_quiet[k])
      c.wake_cycles[k] = static_cast<uint64_t>(c.after_wake[k] - c.after_quiet[k]);
  }
  c.handoffs = static_cast<int64_t>(gaps.size());
  // Too few to be a latency rather than an accident of two events.
  if (gaps.size() < 20) return;
  // The mean, since what a model of the waits must get right is their sum; gaps past 1 ms
  // (the waiter's vCPU preempted) left out, and counted.
  double sum = 0;
  int64_t kept = 0;
  for (uint64_t g : gaps)
    if (g < 1'000'000) sum += static_cast<double>(g), ++kept;
  c.handoff_outliers = c.handoffs - kept;
  c.handoff_cycles = kept > 0 ? static_cast<uint64_t>(sum / kept) : 0;
  std::sort(gaps.begin(), gaps.end());
  c.handoff_median_cycles = gaps[gaps.size() / 2];
  if (kept < 20) return;
  const int n = SimCalibration::kHandoffQuantiles;
  for (int q = 0; q < n; ++q)
    c.handoff_quantiles.push_back(gaps[static_cast<size_t>((q + 0.5) / n * static_cast<double>(kept))]);
}

// Every lock event's exclusive hold and the gap after it, worker by worker.
std::vector<LockHold> Holds(const Trace& trace) {
  std::vector<LockHold> holds;
  size_t at = 0;
  for (uint64_t k : EventsPerWorker(trace)) {
    ExclusiveHolds(trace.events.data() + at, k, [&](const TraceEvent& e, uint64_t hold, uint64_t after) {
      holds.push_back({e.start, e.mid, e.end, hold, after, e.a, e.worker, e.code});
    });
    at += k;
  }
  return holds;
}

// Barrier wake-ups: each worker's idle stretches against the short ones of the others that
// begin inside them (the last arrival's pass through the barrier).
void MeasureWakeups(const Trace& trace, SimCalibration& c) {
  std::vector<std::vector<std::pair<uint64_t, uint64_t>>> idle;  // per worker, sorted
  size_t at = 0;
  for (uint64_t k : EventsPerWorker(trace)) {
    idle.emplace_back();
    for (size_t i = at; i < at + k; ++i)
      if (trace.events[i].kind == TraceKind::kIdle)
        idle.back().push_back({trace.events[i].start, trace.events[i].end});
    std::sort(idle.back().begin(), idle.back().end());
    at += k;
  }
  double sum = 0;
  for (size_t w = 0; w < idle.size(); ++w)
    for (const auto& [a0, a1] : idle[w]) {
      uint64_t arrival = 0;  // the latest short stretch of another worker inside [a0, a1)
      for (size_t o = 0; o < idle.size(); ++o) {
        if (o == w) continue;
        auto it = std::lower_bound(idle[o].begin(), idle[o].end(), std::make_pair(a0, uint64_t{0}));
        for (; it != idle[o].end() && it->first < a1; ++it)
          if ((it->second - it->first) * 10 <= a1 - a0) arrival = std::max(arrival, it->first);
      }
      if (arrival == 0 || a1 - arrival >= 1'000'000) continue;
      sum += static_cast<double>(a1 - arrival);
      ++c.wakeups;
    }
  if (c.wakeups >= 20) c.wakeup_cycles = static_cast<uint64_t>(sum / c.wakeups);
}

}  // namespace

std::optional<SimCalibration> Calibrate(const Trace& trace, std::string* why) {
  SimCalibration c;
  try {
    if (!trace.header.value("complete", false)) throw SimTraceError("the trace is cut short");
    const std::vector<uint64_t> per_worker = EventsPerWorker(trace);
    if (per_worker.size() < 2)
      throw SimTraceError("a trace of one worker: nothing shared to measure (record one on 2 threads or more)");
    Measure(Holds(trace), c);
    MeasureWakeups(trace, c);
    size_t at = 0;
    for (uint64_t k : per_worker) {
      double sum = 0;
      TakeGaps(trace.events.data() + at, k, &sum, &c.take_gaps);
      c.take_gap += sum;
      at += k;
    }
    if (c.take_gaps > 0) c.take_gap /= static_cast<double>(c.take_gaps);
    c.scene = trace.header.value("scene", "");
    c.patches = trace.header.value("patches", 0);
  } catch (const std::exception& e) {
    *why = e.what();
    return std::nullopt;
  }
  return c;
}

void CalibrateFor(const SimWorkload& w, SimCalibration& c) {
  c.shared_cycles = {};
  c.release_cycles = {};
  c.take_cycles = 0;
  if (w.traced_threads != 1) return;  // its costs already are those of a shared machine
  // A section's slow-down is its own scene's: another scene's sections are other work.
  if (c.scene != w.scene || c.patches != w.patches) return;
  if (w.variant == "element" && w.take_gaps >= 20 && c.take_gaps >= 20 && c.take_gap > w.take_gap)
    c.take_cycles = static_cast<uint64_t>(c.take_gap - w.take_gap);
  for (int k = 0; k < kLockClasses; ++k)
    if (w.acquisitions[k] >= 20 && c.same_count[k] >= 20 && c.same_hold[k] > w.mean_hold[k])
      c.shared_cycles[k] = static_cast<uint64_t>(c.same_hold[k] - w.mean_hold[k]);
  for (int k = 0; k < kLockClasses; ++k)
    if (w.acquisitions[k] >= 20 && c.quiet_count[k] >= 20 && c.after_quiet[k] > w.mean_after[k])
      c.release_cycles[k] = static_cast<uint64_t>(c.after_quiet[k] - w.mean_after[k]);
}

}  // namespace hrad
