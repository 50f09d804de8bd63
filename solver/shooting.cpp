// Sequential progressive shooting.
#include "solver/shooting.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include "solver/check.h"
#include "solver/hash.h"
#include "solver/sorted_list.h"

namespace hrad {
namespace {

// SolveOptions::order_seed: a surface drawn among those with at least kOrderShare of the
// top key.
int PerturbedTop(const SortedList& list, int64_t seed, int64_t shot, std::vector<int>& candidates) {
  list.CollectAtLeast(kOrderShare * list.TopKey(), &candidates);
  HRAD_CHECK(!candidates.empty());
  const uint64_t h =
      SplitMix64(static_cast<uint64_t>(seed) ^ SplitMix64(static_cast<uint64_t>(shot)));
  return candidates[h % candidates.size()];
}

// SolveOptions::order_batch: up to `batch` surfaces, the largest unshot power first, each
// with at least kOrderShare of the top key.
void BatchTop(const SortedList& list, int batch, std::vector<int>& out) {
  list.CollectAtLeast(kOrderShare * list.TopKey(), &out);
  std::sort(out.begin(), out.end(), [&](int a, int b) {
    return list.Key(a) != list.Key(b) ? list.Key(a) > list.Key(b) : a < b;
  });
  if (static_cast<int>(out.size()) > batch) out.resize(batch);
}

// One step of SolveOptions::order_batch: every surface of `batch` shoots from a snapshot of
// its unshot light, as concurrent workers do. A transfer into another member waits, as a
// variant defers one into a surface that is shooting, until every member has shot and
// cleared its unshot light.
void ShootBatch(Solver& solver, const std::vector<int>& batch, int64_t first_shot,
                TransferContext& ctx, SortedList& list) {
  std::vector<Element*> snapshots;
  std::vector<Rgb> shot(batch.size()), delivered(batch.size(), Rgb{0, 0, 0});
  for (size_t i = 0; i < batch.size(); ++i) {
    const int e = batch[i];
    solver.Flush(e, solver.root(e));
    solver.RepayDebt(e, solver.root(e));
    snapshots.push_back(DeepCopyHierarchy(solver.root(e), solver.layout(e), *ctx.allocator));
    shot[i] = solver.UnshotPowerRgb(e, snapshots.back());
  }
  auto member = [&](int r) { return std::find(batch.begin(), batch.end(), r) != batch.end(); };
  std::vector<std::vector<int>> deferred(batch.size());
  std::vector<int> receivers;
  ctx.emitter_source = nullptr;  // each snapshot is whole
  auto shoot = [&](size_t i, int r) {
    solver.Transfer(batch[i], snapshots[i], r, solver.root(r), ctx);
    solver.RecordIncident(r, ctx.incident);
    for (int c = 0; c < kChannels; ++c) delivered[i][c] += ctx.incident[c];
    solver.PushPull(r, solver.root(r));
    list.Update(r, solver.UnshotPower(r, solver.root(r)));
  };
  for (size_t i = 0; i < batch.size(); ++i) {
    solver.ShotReceivers(batch[i], snapshots[i], first_shot + static_cast<int64_t>(i), ctx,
                         receivers);
    for (int r : receivers) {
      if (member(r)) {
        deferred[i].push_back(r);
      } else {
        shoot(i, r);
      }
    }
  }
  for (int e : batch) {
    solver.ClearUnshot(e, solver.root(e));
    list.Update(e, 0);
  }
  for (size_t i = 0; i < batch.size(); ++i)
    for (int r : deferred[i]) shoot(i, r);
  for (size_t i = 0; i < batch.size(); ++i) {
    const int e = batch[i];
    solver.Owe(e, solver.SettleShot(shot[i], delivered[i]));
    FreeHierarchy(snapshots[i], solver.layout(e));
  }
}

}  // namespace

SolveStats RunShooting(Solver& solver, const ProgressFn& progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  SolveStats stats;
  TransferContext ctx;
  ctx.allocator = &solver.allocator();
  solver.Initialize(ctx);

  const int n = solver.patch_count();
  SortedList list(n);
  for (int i = 0; i < n; ++i) list.Update(i, solver.UnshotPower(i, solver.root(i)));
  list.Resum();
  stats.initial_unshot = list.Total();
  auto convergence = [&] {
    return stats.initial_unshot > 0 ? 1 - std::max(0.0, list.Total()) / stats.initial_unshot : 1.0;
  };
  const double target = solver.options().convergence;
  std::vector<int> receivers, candidates;
  auto report = [&] {
    if (!progress) return;
    const auto now = Clock::now();
    if (now - last_report > std::chrono::milliseconds(500)) {
      last_report = now;
      progress({stats.shooting_iterations, convergence(), solver.element_count(),
                std::chrono::duration<double>(now - start).count()});
    }
  };
  while (convergence() < target) {
    if (stats.shooting_iterations >= solver.options().max_shots) {
      stats.stopped_at_max_shots = true;
      break;
    }
    int e = list.Top();
    if (e < 0 || !(list.TopKey() > 0)) break;
    if (solver.options().order_batch > 1) {
      BatchTop(list, solver.options().order_batch, candidates);
      ShootBatch(solver, candidates, stats.shooting_iterations, ctx, list);
      const int64_t before = stats.shooting_iterations;
      stats.shooting_iterations += static_cast<int64_t>(candidates.size());
      if (stats.shooting_iterations / 256 != before / 256) list.Resum();
      report();
      continue;
    }
    if (solver.options().order_seed != 0)
      e = PerturbedTop(list, solver.options().order_seed, stats.shooting_iterations, candidates);
    Element* emitter = solver.root(e);
    solver.Flush(e, emitter);  // its subtree is read as the emitter
    solver.RepayDebt(e, emitter);
    solver.ShotReceivers(e, emitter, stats.shooting_iterations, ctx, receivers);
    // The emitter shoots from a lazy copy of itself, as every parallel variant's workers do:
    // where a transfer refines the emitter side, the children are scratch, freed after the
    // shot. They would carry nothing the mesh needs (pushed polynomials, zero once the shot
    // is done), only memory, push/pull time and element counts that the variants, which
    // cannot keep them, would not match (issue 13).
    Element* shooter = CopyRoot(emitter, solver.layout(e), *ctx.allocator);
    ctx.emitter_source = emitter;
    const Rgb shot = solver.UnshotPowerRgb(e, emitter);
    Rgb delivered{0, 0, 0};
    for (int r : receivers) {
      solver.Transfer(e, shooter, r, solver.root(r), ctx);
      solver.RecordIncident(r, ctx.incident);
      for (int c = 0; c < kChannels; ++c) delivered[c] += ctx.incident[c];
      solver.PushPull(r, solver.root(r));
      list.Update(r, solver.UnshotPower(r, solver.root(r)));
    }
    ctx.emitter_source = nullptr;
    FreeHierarchy(shooter, solver.layout(e));
    solver.ClearUnshot(e, emitter);
    solver.Owe(e, solver.SettleShot(shot, delivered));
    list.Update(e, 0);
    if (++stats.shooting_iterations % 256 == 0) list.Resum();
    report();
  }
  solver.FlushAll();
  list.Resum();
  stats.convergence = convergence();
  stats.counters = ctx.counters;
  const HierarchyCounts counts = solver.Counts();
  stats.elements = counts.elements;
  stats.leaves = counts.leaves;
  stats.element_budget_reached = solver.element_budget_reached();
  stats.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return stats;
}

}  // namespace hrad
