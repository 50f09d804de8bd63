// Shared start-up and wrap-up of the parallel variants.
#include "variants/run_common.h"

#include <stdexcept>

#include "variants/registry.h"

namespace hrad {

std::unique_ptr<Scheduler> MakeScheduler(const VariantOptions& options, std::string_view variant) {
  const std::string why = SchedulerRefuses(options.scheduler, std::string(variant));
  if (!why.empty()) throw std::invalid_argument(why);
  return SchedulerRegistry::Create(options.scheduler);
}

void InitializeCore(Solver& core) {
  TransferContext ctx;
  ctx.allocator = &core.allocator();
  core.Initialize(ctx);
}

VariantStats FinishRun(SharedState& state, std::vector<Worker>& workers,
                       std::vector<WorkerCounters>& counters, Arenas& arenas, int64_t shots,
                       const RunStart& start) {
  state.MergeRemaining(workers[0]);
  state.core().FlushAll();
  state.list().Resum();
  VariantStats stats;
  stats.solve.shooting_iterations = shots;
  stats.solve.initial_unshot = state.initial_unshot();
  stats.solve.convergence = state.Convergence();
  stats.solve.stopped_at_max_shots = shots >= state.core().options().max_shots;
  CollectWorkerStats(workers, stats);
  stats.workers = counters;
  const HierarchyCounts c = state.core().Counts();
  stats.solve.elements = c.elements;
  stats.solve.leaves = c.leaves;
  stats.solve.element_budget_reached = state.core().element_budget_reached();
  stats.memory = arenas.Stats();
  stats.memory += state.core().allocator().Stats();
  for (auto& a : arenas.owned) state.core().AdoptAllocator(std::move(a));
  arenas.owned.clear();
  stats.begin_cycles = start.cycles;
  stats.end_cycles = ReadCycles();
  stats.solve.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start.time).count();
  return stats;
}

void ProgressClock::Maybe(Probe& probe, SharedState& state, int64_t shots) {
  const auto now = std::chrono::steady_clock::now();
  const int64_t ms = std::chrono::duration_cast<std::chrono::milliseconds>(now - start_).count();
  int64_t last = last_ms_.load(std::memory_order_relaxed);
  if (ms - last < 500 || !last_ms_.compare_exchange_strong(last, ms)) return;
  probe.OnProgress({shots, state.Convergence(), state.core().element_count(), ms / 1000.0});
}

}  // namespace hrad
