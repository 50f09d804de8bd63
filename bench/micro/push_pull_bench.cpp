// Push/pull of a uniformly subdivided hierarchy with radiosity gathered at every level.
#include <benchmark/benchmark.h>

#include "scenes/builtin.h"
#include "solver/solver.h"

namespace hrad {
namespace {

void SubdivideTo(Element* e, int levels, Shape shape, const ElementLayout& l,
                 ElementAllocator& alloc) {
  if (levels == 0) return;
  Subdivide(e, shape, l, alloc);
  for (int c = 0; c < kChildren; ++c) SubdivideTo(l.Child(e, c), levels - 1, shape, l, alloc);
}

void GatherEverywhere(Element* e, const ElementLayout& l) {
  float* g = l.Gather(e);
  for (int i = 0; i < kChannels * l.count(); ++i) g[i] = 1e-3f;
  e->touched = 1;
  if (!e->IsLeaf())
    for (int c = 0; c < kChildren; ++c) GatherEverywhere(l.Child(e, c), l);
}

void BM_PushPull(benchmark::State& state) {
  SolveOptions o;
  o.order = static_cast<int>(state.range(0));
  Solver solver(MakeBuiltinScene("parallel-plates"), o);
  const int levels = 5;  // 1365 elements
  SubdivideTo(solver.root(1), levels, Shape::kParallelogram, solver.layout(1), solver.allocator());
  int64_t elements = 0;
  for (auto _ : state) {
    GatherEverywhere(solver.root(1), solver.layout(1));
    solver.PushPull(1, solver.root(1));
    elements += (1 << (2 * (levels + 1))) / 3;
  }
  state.SetItemsProcessed(elements);
}
BENCHMARK(BM_PushPull)->DenseRange(1, 3)->ArgName("order");

// The regression check's copy (bench/regression/cases.json): a fixed iteration count, so
// that its instruction count under cachegrind is the same from run to run.
BENCHMARK(BM_PushPull)->Name("fixed/push_pull")->Arg(2)->Iterations(200);

}  // namespace
}  // namespace hrad
