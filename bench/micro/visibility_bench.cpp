// Visibility rays per second: segments between random points of the Cornell box's surfaces.
#include <benchmark/benchmark.h>

#include <random>

#include "scenes/builtin.h"
#include "solver/visibility.h"

namespace hrad {
namespace {

void BM_VisibilityRays(benchmark::State& state) {
  const Scene scene = MakeBuiltinScene("cornell");
  const Visibility vis(scene);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  const int batch = static_cast<int>(state.range(0));
  std::vector<Segment> segs(4096);
  std::vector<int> a(segs.size()), b(segs.size());
  for (size_t i = 0; i < segs.size(); ++i) {
    a[i] = static_cast<int>(rng() % scene.patches.size());
    b[i] = static_cast<int>(rng() % scene.patches.size());
    double s = u(rng), t = u(rng);
    if (scene.patches[a[i]].shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;
    segs[i].x = scene.patches[a[i]].Point(s, t);
    s = u(rng), t = u(rng);
    if (scene.patches[b[i]].shape == Shape::kTriangle && s + t > 1) s = 1 - s, t = 1 - t;
    segs[i].y = scene.patches[b[i]].Point(s, t);
  }
  std::vector<uint8_t> blocked(segs.size());
  size_t next = 0;
  int64_t rays = 0, hits = 0;
  for (auto _ : state) {
    vis.Occluded(std::span<const Segment>(segs.data() + next, batch), a[next], b[next],
                 blocked.data());
    hits += blocked[0];
    rays += batch;
    next = (next + batch) % (segs.size() - batch);
  }
  state.SetItemsProcessed(rays);
  state.counters["blocked_first"] = static_cast<double>(hits) / state.iterations();
}
BENCHMARK(BM_VisibilityRays)->Arg(1)->Arg(16)->Arg(81)->ArgName("batch");

// The regression check's copy (bench/regression/cases.json): a fixed iteration count, so
// that its instruction count under cachegrind is the same from run to run.
BENCHMARK(BM_VisibilityRays)->Name("fixed/visibility_rays")->Arg(16)->Iterations(20000);

}  // namespace
}  // namespace hrad
