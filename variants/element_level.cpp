// Element-level parallelism (the paper's section 3.2, third granularity): shots run one at a
// time, in the sequential order, and all workers cooperate inside each shot. Its transfers
// are independent (each has its own receiver; the emitter's unshot radiosity is cleared only
// after the shot), so workers take them from a shared index, largest expected first, and
// run each whole; a transfer whose expected cost exceeds a fair share of the work the shot
// still has (it would finish last, with the others idle) is split instead: its top of
// refinement is expanded into disjoint receiver subtrees, which go to a pool every worker
// drains, and the worker that finishes its last subtree finishes the receiver. The expected
// cost of a transfer is the element pairs measured on the last transfer into that receiver.
#include <algorithm>
#include <atomic>
#include <barrier>
#include <memory>
#include <numeric>
#include <thread>
#include <tuple>

#include "variants/registry.h"
#include "variants/run_common.h"

namespace hrad {
namespace {

// A split transfer: what its subtrees gathered and how many are still running.
struct SplitTransfer {
  int receiver = -1;
  int64_t left = 0;       // subtrees not finished, under `lock`
  int64_t pairs = 0;      // element pairs refined, under `lock`
  Rgb incident{0, 0, 0};  // under `lock`
  InstrumentedMutex lock{LockClass::kReceiver};
};

// One receiver subtree of a split transfer.
struct Piece {
  Element* receiver_element;
  SplitTransfer* transfer;
};

class ElementLevel final : public Variant {
 public:
  std::string_view Name() const override { return "element"; }
  VariantStats Solve(Solver& core, const VariantOptions& options, Probe& probe) override {
    MakeScheduler(options, Name());  // shots in sequential order: the paper's alone
    const RunStart start;
    InitializeCore(core);
    SharedState state(core, options);
    Arenas arenas = Arenas::Make(options.arena, options.threads);
    std::vector<Worker> workers = MakeWorkers(core, options, arenas.per_worker);
    std::vector<WorkerCounters> counters;
    ProgressClock clock(start.time);
    const int n = options.threads;

    // One shot's state, written by worker 0 between the barriers.
    int emitter = -1;
    int64_t shot = -1, shots = 0;
    bool done = false;
    // The shot's culling rays (worker 0's context holds them), traced in blocks by all.
    constexpr size_t kRayBlock = 512;
    bool culling = false;
    std::atomic<size_t> next_block{0}, blocks_done{0};
    std::vector<int> receivers;     // largest expected cost first
    std::vector<int64_t> expected;  // per receiver of the shot
    std::atomic<size_t> next_receiver{0};
    std::atomic<int64_t> work_left{0};  // expected pairs of the receivers not taken
    std::atomic<int> expanding{0};      // workers between taking a receiver and pooling it
    // Element pairs of the last transfer into each surface (-1: none yet).
    std::vector<int64_t> last_pairs(core.patch_count(), -1);
    InstrumentedMutex pool_lock{LockClass::kTaskManager};
    std::vector<Piece> pool;                             // under pool_lock
    std::atomic<size_t> pooled{0};                       // pool.size(), read without the lock
    std::vector<std::unique_ptr<SplitTransfer>> splits;  // under pool_lock
    std::barrier<> phase(n);

    // What the shot delivered, from every worker (for Solver::SettleShot).
    std::atomic<double> delivered[kChannels] = {0, 0, 0};
    auto finish = [&](Worker& w, int receiver, const Rgb& incident, int64_t pairs) {
      core.RecordIncident(receiver, incident);
      for (int c = 0; c < kChannels; ++c) delivered[c].fetch_add(incident[c], std::memory_order_relaxed);
      core.PushPull(receiver, core.root(receiver));
      state.list().Update(receiver, core.UnshotPower(receiver, core.root(receiver)), w.id);
      last_pairs[receiver] = pairs;  // this shot's receivers are distinct
    };
    // Worker 0, between shots: finish the last one, choose the next, make its culling rays.
    auto advance = [&](Worker& w) {
      if (emitter >= 0) {
        const Rgb shot_power = core.UnshotPowerRgb(emitter, core.root(emitter));
        Rgb sent;
        for (int c = 0; c < kChannels; ++c) sent[c] = delivered[c].exchange(0, std::memory_order_relaxed);
        core.ClearUnshot(emitter, core.root(emitter));
        core.Owe(emitter, core.SettleShot(shot_power, sent));
        state.list().Update(emitter, 0, w.id);
        emitter = -1;
      }
      splits.clear();
      if (state.Convergence() >= core.options().convergence || shots >= core.options().max_shots) {
        done = true;
        return;
      }
      emitter = state.list().Top([](int) { return true; });
      if (emitter < 0) {
        done = true;
        return;
      }
      shot = shots++;
      core.Flush(emitter, core.root(emitter));  // its subtree is read as the emitter
      core.RepayDebt(emitter, core.root(emitter));
      culling = n > 1 && core.MakeCullingRays(emitter, shot, w.ctx);
      next_block = 0;
      blocks_done = 0;
    };
    // Every worker, once the shot's culling rays are made: trace blocks of them.
    auto trace = [&](Worker& w) {
      if (!culling) return;
      TransferContext& owner = workers[0].ctx;
      const size_t rays = owner.cull_rays.size(), blocks = (rays + kRayBlock - 1) / kRayBlock;
      for (size_t b = next_block++; b < blocks; b = next_block++) {
        core.TraceCullingRays(emitter, owner, b * kRayBlock, std::min(rays, (b + 1) * kRayBlock),
                              w.ctx);
        blocks_done.fetch_add(1, std::memory_order_release);
      }
    };
    // Worker 0, once every block is traced: the shot's receivers, largest expected first.
    auto plan = [&](Worker& w) {
      if (culling) {
        const size_t blocks = (w.ctx.cull_rays.size() + kRayBlock - 1) / kRayBlock;
        const uint64_t t0 = ReadCycles();
        while (blocks_done.load(std::memory_order_acquire) < blocks) std::this_thread::yield();
        w.counters->AddIdle(t0, ReadCycles());
        core.CollectShotReceivers(emitter, w.ctx, receivers);
      } else {
        core.ShotReceivers(emitter, core.root(emitter), shot, w.ctx, receivers);
      }
      // Expected costs: the last measured, else the mean of those measured (1 at first).
      int64_t known = 0, sum = 0;
      for (int r : receivers)
        if (last_pairs[r] >= 0) ++known, sum += last_pairs[r];
      const int64_t fallback = known > 0 ? std::max<int64_t>(1, sum / known) : 1;
      std::vector<std::pair<int64_t, int>> by_cost;  // (expected pairs, receiver)
      by_cost.reserve(receivers.size());
      for (int r : receivers)
        by_cost.push_back({last_pairs[r] >= 0 ? std::max<int64_t>(1, last_pairs[r]) : fallback, r});
      std::stable_sort(by_cost.begin(), by_cost.end(),
                       [](const auto& a, const auto& b) { return a.first > b.first; });
      expected.resize(by_cost.size());
      for (size_t i = 0; i < by_cost.size(); ++i) std::tie(expected[i], receivers[i]) = by_cost[i];
      work_left = std::accumulate(expected.begin(), expected.end(), int64_t{0});
      next_receiver = 0;
      clock.Maybe(probe, state, shots);
    };

    // A piece of a split transfer; the last one finishes the receiver.
    auto run_piece = [&](Worker& w, Element* copy, const Piece& p) {
      const int64_t pairs_before = w.ctx.counters.element_pairs;
      w.ctx.incident = {0, 0, 0};
      core.RefinePair(emitter, p.transfer->receiver, {p.receiver_element, copy}, w.ctx);
      bool last;
      {
        std::lock_guard<InstrumentedMutex> hold(p.transfer->lock);
        for (int c = 0; c < kChannels; ++c) p.transfer->incident[c] += w.ctx.incident[c];
        p.transfer->pairs += w.ctx.counters.element_pairs - pairs_before;
        last = --p.transfer->left == 0;
      }
      if (last) finish(w, p.transfer->receiver, p.transfer->incident, p.transfer->pairs);
    };
    // A transfer taken from the index: whole, or split into the pool. `expanding` was
    // raised before the index was read; it is lowered once this transfer can no longer
    // add to the pool.
    auto run_transfer = [&](Worker& w, Element* copy, size_t i) {
      const int receiver = receivers[i];
      const int64_t left = work_left.fetch_sub(expected[i]);  // this one included
      const int64_t pairs_before = w.ctx.counters.element_pairs;
      if (n == 1 || expected[i] * n <= left) {
        expanding.fetch_sub(1);
        core.Transfer(emitter, copy, receiver, core.root(receiver), w.ctx);
        finish(w, receiver, w.ctx.incident, w.ctx.counters.element_pairs - pairs_before);
        return;
      }
      w.ctx.incident = {0, 0, 0};
      std::vector<Solver::ElementPair> top =
          core.ExpandTransfer(emitter, copy, receiver, core.root(receiver), w.ctx, 4 * n);
      if (static_cast<int>(top.size()) >= 2 * n) {
        auto split = std::make_unique<SplitTransfer>();
        split->receiver = receiver;
        split->left = static_cast<int64_t>(top.size());
        split->incident = w.ctx.incident;
        split->pairs = w.ctx.counters.element_pairs - pairs_before;
        {
          std::lock_guard<InstrumentedMutex> hold(pool_lock);
          for (const Solver::ElementPair& p : top) pool.push_back({p.receiver, split.get()});
          splits.push_back(std::move(split));
          pooled.store(pool.size(), std::memory_order_release);
        }
        expanding.fetch_sub(1);
        return;
      }
      expanding.fetch_sub(1);  // too few subtrees to share: run them here
      for (const Solver::ElementPair& p : top)
        core.RefinePair(emitter, receiver, {p.receiver, copy}, w.ctx);
      finish(w, receiver, w.ctx.incident, w.ctx.counters.element_pairs - pairs_before);
    };
    auto take_piece = [&](Piece* p) {
      if (pooled.load(std::memory_order_acquire) == 0) return false;  // no lock while empty
      std::lock_guard<InstrumentedMutex> hold(pool_lock);
      if (pool.empty()) return false;
      *p = pool.back();
      pool.pop_back();
      pooled.store(pool.size(), std::memory_order_release);
      return true;
    };

    RunWorkers(workers, counters, probe, [&](Worker& w) {
      for (;;) {
        if (w.id == 0) advance(w);
        uint64_t t0 = ReadCycles();
        phase.arrive_and_wait();  // the emitter and its culling rays are ready (or the run is over)
        w.counters->AddIdle(t0, ReadCycles());
        if (done) return;
        trace(w);
        if (w.id == 0) plan(w);
        t0 = ReadCycles();
        phase.arrive_and_wait();  // the shot's receivers are ready
        w.counters->AddIdle(t0, ReadCycles());
        Element* copy = w.copy->For(emitter, shot, core.root(emitter), w.ctx, w.copies);
        for (;;) {
          Piece p;
          if (take_piece(&p)) {  // split transfers first: they hold up the shot
            ++w.counters->tasks;
            run_piece(w, copy, p);
            continue;
          }
          expanding.fetch_add(1);  // before the index, so no one stops while we may pool
          const size_t i = next_receiver.fetch_add(1);
          if (i < receivers.size()) {
            ++w.counters->tasks;
            run_transfer(w, copy, i);
            continue;
          }
          expanding.fetch_sub(1);
          if (expanding.load() == 0) {
            if (pooled.load(std::memory_order_acquire) == 0)
              break;  // the barrier waits for the rest
            continue;
          }
          t0 = ReadCycles();
          std::this_thread::yield();  // another worker may still pool a split transfer
          w.counters->AddIdle(t0, ReadCycles());
        }
        t0 = ReadCycles();
        phase.arrive_and_wait();  // every transfer of this shot is done
        w.counters->AddIdle(t0, ReadCycles());
      }
    });
    VariantStats stats = FinishRun(state, workers, counters, arenas, shots, start);
    stats.scheduler.runtime_concurrency = n;
    return stats;
  }
};

HRAD_REGISTER_VARIANT(ElementLevel, "element");

}  // namespace
}  // namespace hrad
