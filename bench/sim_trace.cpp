// Own clocks, events per worker, exclusive holds: see sim_trace.h.
#include "bench/sim_trace.h"

namespace hrad {

std::vector<uint64_t> EventsPerWorker(const Trace& trace) {
  const std::vector<uint64_t> per_worker =
      trace.header.value("events_per_worker", std::vector<uint64_t>{});
  uint64_t total = 0;
  for (uint64_t k : per_worker) {
    if (k > trace.events.size() - total) throw SimTraceError("events per worker add up to more than the events");
    total += k;
  }
  if (total != trace.events.size()) throw SimTraceError("events per worker do not add up to the events");
  if (per_worker.empty() || per_worker.size() > 4096)
    throw SimTraceError(std::to_string(per_worker.size()) + " workers (1 to 4096)");
  return per_worker;
}

void ExclusiveHolds(const TraceEvent* ev, size_t n,
                    const std::function<void(const TraceEvent&, uint64_t, uint64_t)>& visit) {
  const OwnClock own(ev, n);
  std::vector<uint64_t> steps;  // every boundary of every event, raw
  steps.reserve(2 * n);
  std::vector<uint32_t> locks;
  for (size_t i = 0; i < n; ++i) {
    steps.push_back(ev[i].start);
    if (ev[i].end != ev[i].start) steps.push_back(ev[i].end);
    if (ev[i].kind == TraceKind::kLock) locks.push_back(static_cast<uint32_t>(i));
  }
  std::sort(steps.begin(), steps.end());
  std::sort(locks.begin(), locks.end(), [&](uint32_t x, uint32_t y) {
    return ev[x].mid != ev[y].mid ? ev[x].mid < ev[y].mid : ev[x].end > ev[y].end;
  });
  std::vector<uint64_t> hold(locks.size()), after(locks.size());
  std::vector<size_t> open;  // the sections containing the current one, innermost last
  for (size_t j = 0; j < locks.size(); ++j) {
    const TraceEvent& e = ev[locks[j]];
    hold[j] = own(e.end) - own(e.mid);
    const auto next = std::upper_bound(steps.begin(), steps.end(), e.end);
    after[j] = next == steps.end() ? 0 : own(*next) - own(e.end);
    while (!open.empty() && ev[locks[open.back()]].end <= e.mid) open.pop_back();
    if (!open.empty() && e.end <= ev[locks[open.back()]].end) {
      uint64_t& parent = hold[open.back()];
      parent -= std::min(parent, hold[j] + after[j]);
    }
    open.push_back(j);
  }
  for (size_t j = 0; j < locks.size(); ++j) visit(ev[locks[j]], hold[j], after[j]);
}

void TakeGaps(const TraceEvent* ev, size_t n, double* sum, int64_t* count) {
  // Events are recorded at their end; the next transfer recorded after a transfer is the
  // next one the worker ran.
  const TraceEvent* last = nullptr;  // the last whole transfer, nothing but phases since
  for (size_t i = 0; i < n; ++i) {
    const TraceEvent& e = ev[i];
    if (e.kind == TraceKind::kPhase) continue;
    if (e.kind == TraceKind::kTransfer && e.code == 0) {
      if (last != nullptr && e.start >= last->end && e.start - last->end < 1'000'000)
        *sum += static_cast<double>(e.start - last->end), ++*count;
      last = &e;
      continue;
    }
    last = nullptr;
  }
}

}  // namespace hrad
