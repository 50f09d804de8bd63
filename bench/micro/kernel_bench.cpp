// Coupling cost per element pair: one accepted link (kernel samples, visibility if any,
// projection onto the receiver basis), far and near field, per order.
#include <benchmark/benchmark.h>

#include "scenes/builtin.h"
#include "solver/solver.h"

namespace hrad {
namespace {

// A huge epsilon accepts the root pair: one Transfer() is one element pair.
void BM_LinkPerElementPair(benchmark::State& state) {
  const int order = static_cast<int>(state.range(0));
  const bool near = state.range(1) != 0;
  SolveOptions o;
  o.order = order;
  o.epsilon = 1e9;
  Solver solver(MakeBuiltinScene(near ? "perpendicular-plates" : "parallel-plates:distance=3"), o);
  TransferContext ctx;
  ctx.allocator = &solver.allocator();
  solver.Initialize(ctx);
  for (auto _ : state) {
    solver.Transfer(0, solver.root(0), 1, solver.root(1), ctx);
    benchmark::DoNotOptimize(ctx.incident);
  }
  state.SetItemsProcessed(ctx.counters.element_pairs);
  state.SetLabel(near ? "near field (analytic inner integral)" : "far field (product Gauss)");
}
BENCHMARK(BM_LinkPerElementPair)->ArgsProduct({{1, 2, 3}, {0, 1}})->ArgNames({"order", "near"});

// The regression check's copy (bench/regression/cases.json): a fixed iteration count, so
// that its instruction count under cachegrind is the same from run to run.
BENCHMARK(BM_LinkPerElementPair)->Name("fixed/link")->Args({2, 1})->Iterations(20000);

// A refined transfer: the whole hierarchical refinement of one surface pair.
void BM_RefinedTransfer(benchmark::State& state) {
  SolveOptions o;
  o.order = static_cast<int>(state.range(0));
  o.epsilon = 1e-4;
  Solver solver(MakeBuiltinScene("perpendicular-plates"), o);
  TransferContext ctx;
  ctx.allocator = &solver.allocator();
  solver.Initialize(ctx);
  solver.Transfer(0, solver.root(0), 1, solver.root(1), ctx);  // mesh built once
  for (auto _ : state) {
    solver.Transfer(0, solver.root(0), 1, solver.root(1), ctx);
    benchmark::DoNotOptimize(ctx.incident);
  }
  state.SetItemsProcessed(ctx.counters.element_pairs);
}
BENCHMARK(BM_RefinedTransfer)->DenseRange(1, 3)->ArgName("order");

// The regression check's copy (bench/regression/cases.json): a fixed iteration count, so
// that its instruction count under cachegrind is the same from run to run.
BENCHMARK(BM_RefinedTransfer)->Name("fixed/refined_transfer")->Arg(2)->Iterations(20);

}  // namespace
}  // namespace hrad
