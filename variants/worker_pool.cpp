// Worker threads.
#include "variants/worker_pool.h"

#include <algorithm>
#include <thread>

namespace hrad {

std::vector<Worker> MakeWorkers(const Solver& core, const VariantOptions& options,
                                const std::vector<ElementAllocator*>& allocators) {
  std::vector<Worker> workers(options.threads);
  for (int i = 0; i < options.threads; ++i) {
    workers[i].id = i;
    workers[i].ctx.allocator = allocators[i];
    workers[i].copy = std::make_unique<EmitterCopy>(core, options.lazy_copy);
  }
  return workers;
}

void RunWorkers(std::vector<Worker>& workers, std::vector<WorkerCounters>& counters,
                Probe& probe, const std::function<void(Worker&)>& body) {
  counters.assign(workers.size(), WorkerCounters{});
  for (size_t i = 0; i < workers.size(); ++i) workers[i].counters = &counters[i];
  std::vector<std::thread> threads;
  threads.reserve(workers.size());
  for (Worker& w : workers) {
    threads.emplace_back([&w, &probe, &body] {
      SetCurrentWorkerCounters(w.counters, w.id);
      probe.OnWorkerStart(w.id);
      w.counters->start_cycles = ReadCycles();
      w.counters->StartClock(w.counters->start_cycles);
      body(w);
      w.copy->Reset();
      const uint64_t stop = ReadCycles();
      w.counters->SwitchPhase(Phase::kScheduling, stop);
      w.counters->stop_cycles = stop;
      probe.OnWorkerStop(w.id);
      SetCurrentWorkerCounters(nullptr);
    });
  }
  for (auto& t : threads) t.join();
  uint64_t last = 0;
  for (const WorkerCounters& c : counters) last = std::max(last, c.stop_cycles);
  for (WorkerCounters& c : counters) {
    c.idle_barrier_cycles = last - c.stop_cycles;
    c.Trace(TraceKind::kBarrier, 0, 0, c.stop_cycles, last);  // its thread has ended
    const uint64_t total = c.stop_cycles - c.start_cycles;
    c.busy_cycles = total > c.idle_task_cycles ? total - c.idle_task_cycles : 0;
  }
}

void CollectWorkerStats(const std::vector<Worker>& workers, VariantStats& stats) {
  for (const Worker& w : workers) {
    stats.solve.counters += w.ctx.counters;
    stats.lures.lures += w.lures.lures;
    stats.lures.merged_directly += w.lures.merged_directly;
    stats.lures.merged_pending += w.lures.merged_pending;
    stats.lures.heuristic += w.lures.heuristic;
    stats.copies.copies += w.copies.copies;
    stats.copies.elements_copied += w.copies.elements_copied;
  }
  stats.copies.elements_copied += kChildren * stats.solve.counters.copied_blocks;
  stats.copies.elements_pushed = kChildren * stats.solve.counters.pushed_blocks;
}

}  // namespace hrad
