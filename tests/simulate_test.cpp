// `hrad simulate` against known answers: synthetic traces in the shape the variants record
// (independent equal tasks scale to P; one lock held through every task gives 1; a serial
// set-up gives Amdahl's bound; a sorted-list lock held for a share f of every task
// saturates at 1/f), the buckets adding up to P x time, a trace written and read back
// identical, bad traces refused with exit 2, and real traced runs of every variant replayed
// at their own thread count within a stated error of their measured time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/sim_calibration.h"
#include "bench/sim_engine.h"
#include "bench/sim_workload.h"
#include "bench/simulate.h"
#include "bench/trace_file.h"
#include "solver/sync.h"
#include "tests/hrad_command.h"

namespace hrad {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandRun;
using testing::Hrad;
using testing::ReadJson;

constexpr double kHz = 1e9;

struct Task {
  int receiver;
  uint64_t cycles;
  LockClass lock = LockClass::kCount;  // a lock held for the last `share` of the task
  uint32_t mutex = 0;
  double share = 0;
};

// One worker's events in the shape variants/task_manager.cpp records them (transfer level,
// lures off, one thread), or, with `element`, in element_level.cpp's (barriers as idle).
class Synthetic {
 public:
  explicit Synthetic(std::string variant = "transfer") : variant_(std::move(variant)) {}

  void Shot(int emitter, const std::vector<Task>& tasks) {
    if (variant_ == "element") return ElementShot(emitter, tasks);
    Section([&] { Event(TraceKind::kShot, 0, t_, t_, t_, emitter); });
    for (const Task& k : tasks) {
      Section([] {});
      Body(emitter, k);
      Section([] {});
    }
    Event(TraceKind::kShot, 1, t_, t_, t_, emitter);
    t_ += 10;
    Section([] {});
  }

  // Element level: each shot's plan culls its receivers with rays, as Solver::ShotReceivers
  // does on one worker: making them, tracing them, collecting what they met (cycles each).
  void Culling(uint64_t make, uint64_t trace, uint64_t collect) { culling_ = {make, trace, collect}; }

  // `serial`: cycles before the workers start (the run's serial set-up).
  Trace Make(uint64_t serial = 0, const std::string& queue = "optimized") {
    if (variant_ == "element") Idle();  // the last advance finds the run over
    Trace t;
    t.events = events_;
    t.header = {{"format", "hrad trace"},
                {"version", 1},
                {"event_bytes", sizeof(TraceEvent)},
                {"variant", variant_},
                {"threads", 1},
                {"scene", "synthetic"},
                {"patches", 1000},
                {"cycles_per_second", kHz},
                {"begin_cycles", kStart - serial},
                {"end_cycles", t_},
                {"wall_seconds", static_cast<double>(t_ - (kStart - serial)) / kHz},
                {"accounting", {{"lock_wait_seconds", json::object()}}},
                {"options",
                 {{"queue", queue}, {"lures", false}, {"lazy_copy", true},
                  {"arena", "thread"}, {"scheduler", "paper"}}},
                {"complete", true},
                {"dropped_events", 0},
                {"workers", 1},
                {"events", events_.size()},
                {"events_per_worker", {events_.size()}}};
    return t;
  }

 private:
  static constexpr uint64_t kStart = 1'000'000'000'000;
  void Event(TraceKind kind, uint8_t code, uint64_t start, uint64_t mid, uint64_t end,
             uint32_t a = 0, uint32_t b = 0) {
    events_.push_back(MakeTraceEvent(kind, code, start, mid, end, a, b));
  }
  // A task-manager section of 10 cycles around whatever `inside` records at its middle.
  template <class F>
  void Section(F&& inside) {
    const uint64_t s = t_;
    t_ += 5;
    inside();
    t_ += 5;
    Event(TraceKind::kLock, static_cast<uint8_t>(LockClass::kTaskManager), s, s, t_, 1000);
  }
  void Body(int emitter, const Task& k) {
    const uint64_t s = t_;
    t_ += k.cycles;
    Event(TraceKind::kTransfer, 0, s, s, t_, emitter, k.receiver);
    if (k.lock != LockClass::kCount) {
      const uint64_t held = static_cast<uint64_t>(std::llround(k.share * k.cycles));
      Event(TraceKind::kLock, static_cast<uint8_t>(k.lock), t_ - held, t_ - held, t_, k.mutex);
    }
  }
  void Idle() {
    Event(TraceKind::kIdle, 0, t_, t_, t_ + 1);
    t_ += 1;
  }
  void ElementShot(int emitter, const std::vector<Task>& tasks) {
    t_ += 10;  // advance
    Idle();
    t_ += 10;  // plan
    for (const uint64_t cycles : culling_) {  // the receivers phase's stretches
      const uint64_t s = t_;
      t_ += cycles;
      Event(TraceKind::kPhase, static_cast<uint8_t>(Phase::kReceivers), s, s, t_);
    }
    Idle();
    for (const Task& k : tasks) Body(emitter, k);
    Idle();
  }

  std::string variant_;
  std::vector<uint64_t> culling_;
  uint64_t t_ = kStart;
  std::vector<TraceEvent> events_;
};

SimWorkload Workload(const Trace& t, const std::string& queue = "") {
  std::string why;
  std::optional<SimWorkload> w = ExtractWorkload(t, queue, &why);
  EXPECT_TRUE(w) << why;
  return w ? *w : SimWorkload{};
}

double SpeedUp(const SimWorkload& w, int p) {
  return Simulate(w, 1, {}).seconds / Simulate(w, p, {}).seconds;
}

// Every cycle of every processor in one bucket.
void ExpectAddsUp(const SimWorkload& w, const SimResult& r) {
  uint64_t lock = 0;
  for (uint64_t c : r.counts.lock_wait) lock += c;
  for (uint64_t c : r.counts.migration) lock += c;
  for (uint64_t c : r.counts.wake) lock += c;
  const uint64_t parallel = r.cycles - w.serial_cycles;
  EXPECT_EQ(r.counts.compute + r.counts.idle + r.counts.final_barrier + lock,
            static_cast<uint64_t>(r.threads) * parallel)
      << r.threads << " processors";
}

std::vector<Task> Equal(int n, uint64_t cycles, int first_receiver = 100) {
  std::vector<Task> v;
  for (int i = 0; i < n; ++i) v.push_back({first_receiver + i, cycles});
  return v;
}

// A naive-list trace: `shots` shots of 64 equal tasks, each ending in a sorted-list section
// of `share` of it; simulated with the sorted list `queue` ("": the trace's).
SimWorkload SortedListWorkload(uint64_t cycles, double share, int shots,
                               const std::string& queue = "") {
  Synthetic s;
  std::vector<Task> tasks = Equal(64, cycles);
  for (Task& t : tasks) t.lock = LockClass::kSortedList, t.mutex = 3, t.share = share;
  for (int shot = 0; shot < shots; ++shot) s.Shot(shot, tasks);
  return Workload(s.Make(0, "naive"), queue);
}

TEST(SimulateSynthetic, IndependentEqualTasksScaleToP) {
  Synthetic s;
  for (int shot = 0; shot < 50; ++shot) s.Shot(shot, Equal(64, 1'000'000));
  const SimWorkload w = Workload(s.Make());
  ASSERT_EQ(w.shots.size(), 50u);
  ASSERT_EQ(w.shots[0].transfers.size(), 64u);
  EXPECT_NEAR(Simulate(w, 1, {}).seconds, s.Make().header["wall_seconds"].get<double>(), 1e-9);
  for (int p : {1, 2, 4, 8, 16, 32, 64}) {
    EXPECT_NEAR(SpeedUp(w, p), p, 0.01 * p) << p << " processors";
    ExpectAddsUp(w, Simulate(w, p, {}));
  }
}

TEST(SimulateSynthetic, OneLockHeldThroughEveryTaskGivesOne) {
  Synthetic s;
  std::vector<Task> tasks = Equal(64, 1'000'000);
  for (Task& t : tasks) t.lock = LockClass::kAllocator, t.mutex = 7, t.share = 1.0;
  constexpr int kShots = 20;
  for (int shot = 0; shot < kShots; ++shot) s.Shot(shot, tasks);
  const SimWorkload w = Workload(s.Make());
  for (int p : {2, 8, 64}) {
    const SimResult r = Simulate(w, p, {});
    EXPECT_NEAR(SpeedUp(w, p), 1.0, 0.01) << p << " processors";
    // Everyone but the holder waits, (P - 1) / P of P x time, but for the last P tasks, when
    // those done with theirs wait at the end instead.
    const double wait = static_cast<double>(r.counts.lock_wait[static_cast<int>(LockClass::kAllocator)]);
    const double share = wait / (static_cast<double>(r.cycles) * p), full = (p - 1.0) / p;
    EXPECT_LE(share, full) << p;
    EXPECT_GE(share, full * (1 - static_cast<double>(p) / (kShots * 64)) - 0.01) << p;
    ExpectAddsUp(w, r);
  }
}

TEST(SimulateSynthetic, ASerialSetUpGivesAmdahlsBound) {
  Synthetic s;
  for (int shot = 0; shot < 50; ++shot) s.Shot(shot, Equal(64, 1'000'000));
  const uint64_t parallel = static_cast<uint64_t>(Workload(s.Make()).shots.size()) * 64 * 1'000'000;
  for (double serial_share : {0.05, 0.2, 0.5}) {
    const uint64_t serial = static_cast<uint64_t>(serial_share / (1 - serial_share) * parallel);
    const SimWorkload w = Workload(s.Make(serial));
    for (int p : {2, 8, 64}) {
      const double amdahl = 1 / (serial_share + (1 - serial_share) / p);
      EXPECT_NEAR(SpeedUp(w, p), amdahl, 0.01 * amdahl) << serial_share << ", " << p;
    }
  }
}

TEST(SimulateSynthetic, ASortedListShareSaturatesAtItsInverse) {
  // Naive sorted list: every receiver update under one lock, here a tenth of each task.
  const SimWorkload w = SortedListWorkload(1'000'000, 0.1, 40);
  for (int p : {2, 4}) EXPECT_GE(SpeedUp(w, p), 0.97 * p) << p;  // far below saturation
  for (int p : {16, 32, 64}) EXPECT_NEAR(SpeedUp(w, p), 10.0, 0.2) << p;  // the lock's bound
  // The same trace with the optimized list (no lock): the sections go, and it scales.
  const SimWorkload optimized = SortedListWorkload(1'000'000, 0.1, 40, "optimized");
  EXPECT_EQ(optimized.sorted_list_sections_dropped, 40 * 64);
  EXPECT_NEAR(SpeedUp(optimized, 32), 32, 0.32);
}

TEST(SimulateSynthetic, ElementLevelSharesEachShot) {
  Synthetic s("element");
  for (int shot = 0; shot < 30; ++shot) s.Shot(shot, Equal(48, 1'000'000));
  const SimWorkload w = Workload(s.Make());
  ASSERT_EQ(w.shots.size(), 30u);
  ASSERT_EQ(w.shots[0].transfers.size(), 48u);
  for (int p : {1, 2, 4, 8, 16}) {
    EXPECT_GE(SpeedUp(w, p), 0.97 * p) << p;
    EXPECT_LE(SpeedUp(w, p), 1.0001 * p) << p;
    ExpectAddsUp(w, Simulate(w, p, {}));
  }
  // One transfer far larger than the rest: whole, it would hold the shot; split, it does not.
  Synthetic big("element");
  for (int shot = 0; shot < 10; ++shot) {
    std::vector<Task> tasks = Equal(15, 100'000);
    tasks.push_back({99, 10'000'000});
    big.Shot(shot, tasks);
  }
  const SimWorkload wb = Workload(big.Make());
  const SimResult r = Simulate(wb, 8, {});
  EXPECT_GT(r.splits, 0);
  EXPECT_GT(SpeedUp(wb, 8), 6.0);
}

// On more workers only the culling rays' tracing is shared in blocks; worker 0 makes the rays
// before and collects what they met after (variants/element_level.cpp). All three shared,
// office-floor's 2-thread element level was simulated 22 % fast (the collection is a third
// of the receivers phase there).
TEST(SimulateSynthetic, ElementLevelSharesOnlyTheCullingRaysTracing) {
  Synthetic s("element");
  s.Culling(100'000, 1'000'000, 500'000);
  for (int shot = 0; shot < 20; ++shot) s.Shot(shot, Equal(8, 1'000'000));
  const SimWorkload w = Workload(s.Make());
  for (int p : {1, 2, 4, 8}) {
    const double want = 20 * (600'000 + (1'000'000 + 8'000'000) / p) / kHz;
    EXPECT_NEAR(Simulate(w, p, {}).seconds, want, 0.002 * want) << p;
    ExpectAddsUp(w, Simulate(w, p, {}));
  }
}

// A calibration trace of two workers' events, whole.
Trace TwoWorkers(const std::vector<TraceEvent>& w0, const std::vector<TraceEvent>& w1) {
  Trace t;
  t.events = w0;
  t.events.insert(t.events.end(), w1.begin(), w1.end());
  t.header = {{"complete", true}, {"events_per_worker", {w0.size(), w1.size()}}};
  return t;
}

// The calibration of two workers' events recorded on the synthetic workloads' scene (a
// section's or a take's slow-down is measured against its own scene only).
std::optional<SimCalibration> CalibrateOnTheSyntheticScene(const std::vector<TraceEvent>& w0,
                                                           const std::vector<TraceEvent>& w1) {
  Trace tr = TwoWorkers(w0, w1);
  tr.header["scene"] = "synthetic";
  tr.header["patches"] = 1000;
  std::string why;
  std::optional<SimCalibration> c = Calibrate(tr, &why);
  EXPECT_TRUE(c) << why;
  return c;
}

// Two workers taking one mutex in turns, a section after the other's costing 300 cycles more
// than after one's own, every other acquisition waiting 50 cycles past the release: the
// calibration measures both, and the simulator charges the migration where holders change.
TEST(SimulateCalibration, MeasuresHandoffAndMigration) {
  std::vector<TraceEvent> w0, w1;
  uint64_t t = 1'000'000;
  int last = -1;
  for (int i = 0; i < 200; ++i) {
    const int worker = (i / 2) % 2;  // 0 0 1 1 0 0 …: half the acquisitions change holder
    const uint64_t hold = worker == last ? 100 : 400;
    const uint64_t start = worker == last ? t : t - 20;  // a changed holder had waited
    const uint64_t mid = worker == last ? t : t + 50;
    TraceEvent e = MakeTraceEvent(TraceKind::kLock, static_cast<uint8_t>(LockClass::kSortedList),
                                  start, mid, mid + hold, 5);
    e.worker = static_cast<uint16_t>(worker);
    (worker == 0 ? w0 : w1).push_back(e);
    t = mid + hold;
    last = worker;
  }
  Trace tr = TwoWorkers(w0, w1);
  std::string why;
  const std::optional<SimCalibration> c = Calibrate(tr, &why);
  ASSERT_TRUE(c) << why;
  const int k = static_cast<int>(LockClass::kSortedList);
  EXPECT_EQ(c->migration_cycles[k], 300u);
  EXPECT_EQ(c->handoff_cycles, 50u);
  EXPECT_EQ(c->other_count[k], 99);
  // Barrier wake-ups: worker 0 waits [t, t + 4000), worker 1 passes [t + 1000, t + 1010):
  // worker 0 ran 3000 cycles after the arrival that let it go.
  std::vector<TraceEvent> b0, b1;
  for (int i = 0; i < 25; ++i) {
    const uint64_t at = 10'000'000 + 100'000 * static_cast<uint64_t>(i);
    b0.push_back(MakeTraceEvent(TraceKind::kIdle, 0, at, at, at + 4000));
    TraceEvent pass = MakeTraceEvent(TraceKind::kIdle, 0, at + 1000, at + 1000, at + 1010);
    pass.worker = 1;
    b1.push_back(pass);
  }
  const Trace bar = TwoWorkers(b0, b1);
  const std::optional<SimCalibration> cb = Calibrate(bar, &why);
  ASSERT_TRUE(cb) << why;
  EXPECT_EQ(cb->wakeup_cycles, 3000u);
  EXPECT_EQ(cb->wakeups, 25);
  // A 1-worker trace has nothing to calibrate.
  tr.header["events_per_worker"] = {tr.events.size()};
  EXPECT_FALSE(Calibrate(tr, &why));

  // Charged where the holder changes: a sorted-list share of every task costs more on two
  // processors with a migration than without, and the buckets still add up.
  const SimWorkload w = SortedListWorkload(100'000, 0.2, 10);
  SimMachine machine;
  machine.migration_cycles[k] = 10'000;
  const SimResult plain = Simulate(w, 2, {}), shared = Simulate(w, 2, machine);
  EXPECT_GT(shared.counts.migration[k], 0u);
  EXPECT_GT(shared.cycles, plain.cycles);
  ExpectAddsUp(w, shared);
  EXPECT_EQ(Simulate(w, 1, machine).counts.migration[k], 0u);  // one processor: never
}

// Two workers on one mutex. Worker 0 holds it 100 cycles; worker 1 asks 50 cycles in and
// takes it 200 cycles after the release, except one round in five, where worker 0 takes it
// again (never waiting) while worker 1 is still waking and worker 1 holds it 5,000 cycles after
// the release that woke it. The handoff is measured from that release, not from the
// barger's: a mean of 1,160 (from the last release before the acquisition it was 1,100), and
// its quantiles keep the slow mode.
TEST(SimulateCalibration, MeasuresTheHandoffFromTheWakingReleaseWithItsSlowMode) {
  std::vector<TraceEvent> w0, w1;
  const uint8_t list = static_cast<uint8_t>(LockClass::kSortedList);
  uint64_t t = 1'000'000;
  for (int i = 0; i < 200; ++i) {
    w0.push_back(MakeTraceEvent(TraceKind::kLock, list, t, t, t + 100, 5));
    const bool slow = i % 5 == 0;
    if (slow) w0.push_back(MakeTraceEvent(TraceKind::kLock, list, t + 300, t + 300, t + 400, 5));
    const uint64_t got = t + 100 + (slow ? 5000 : 200);
    TraceEvent e = MakeTraceEvent(TraceKind::kLock, list, t + 50, got, got + 100, 5);
    e.worker = 1;
    w1.push_back(e);
    t = got + 1100;
  }
  Trace tr = TwoWorkers(w0, w1);
  std::string why;
  const std::optional<SimCalibration> c = Calibrate(tr, &why);
  ASSERT_TRUE(c) << why;
  EXPECT_EQ(c->handoffs, 200);
  EXPECT_EQ(c->handoff_cycles, 1160u);
  EXPECT_EQ(c->handoff_median_cycles, 200u);
  const std::vector<uint64_t>& q = c->handoff_quantiles;
  ASSERT_EQ(q.size(), static_cast<size_t>(SimCalibration::kHandoffQuantiles));
  EXPECT_EQ(q.front(), 200u);
  EXPECT_EQ(q.back(), 5000u);
  double mean = 0;
  for (uint64_t x : q) mean += static_cast<double>(x) / static_cast<double>(q.size());
  EXPECT_NEAR(mean, 1160, 0.02 * 1160);

  // Drawn from, the waits are not the constant mean's, and a simulation repeats exactly.
  const SimWorkload w = SortedListWorkload(100'000, 0.5, 10);
  SimMachine constant, drawn;
  constant.handoff_cycles = 1160;
  drawn.handoff_quantiles = q;
  const SimResult a = Simulate(w, 2, drawn), b = Simulate(w, 2, drawn), k = Simulate(w, 2, constant);
  const int list_k = static_cast<int>(LockClass::kSortedList);
  EXPECT_EQ(a.cycles, b.cycles);
  EXPECT_EQ(a.counts.lock_wait[list_k], b.counts.lock_wait[list_k]);
  ASSERT_GT(a.counts.contended[list_k], 100u);
  EXPECT_NE(a.counts.lock_wait[list_k], k.counts.lock_wait[list_k]);
  ExpectAddsUp(w, a);
}

// A release that costs 700 cycles more on the 2-worker calibration trace than on the
// workload's 1-thread trace: every release on two processors or more is charged that, in
// the sharing bucket, and none on one.
TEST(SimulateCalibration, ChargesWhatAReleaseCostsMoreWhenShared) {
  const SimWorkload w = SortedListWorkload(100'000, 0.1, 10);
  const int k = static_cast<int>(LockClass::kSortedList);
  ASSERT_EQ(w.acquisitions[k], 640);
  std::vector<TraceEvent> w0, w1;
  uint64_t t = 1'000'000;
  for (int i = 0; i < 100; ++i) {
    std::vector<TraceEvent>& mine = i % 2 == 0 ? w0 : w1;
    TraceEvent lock = MakeTraceEvent(TraceKind::kLock, static_cast<uint8_t>(k), t, t, t + 100, 3);
    const uint64_t after = t + 100 + static_cast<uint64_t>(std::llround(w.mean_after[k])) + 700;
    TraceEvent next = MakeTraceEvent(TraceKind::kTransfer, 0, after, after, t + 2000, 1, 2);
    lock.worker = next.worker = static_cast<uint16_t>(i % 2);
    mine.push_back(lock);
    mine.push_back(next);
    t += 2000;
  }
  std::optional<SimCalibration> c = CalibrateOnTheSyntheticScene(w0, w1);
  ASSERT_TRUE(c);
  CalibrateFor(w, *c);
  EXPECT_EQ(c->release_cycles[k], 700u);
  SimMachine machine;
  machine.release_cycles = c->release_cycles;
  const SimResult two = Simulate(w, 2, machine), plain = Simulate(w, 2, {});
  EXPECT_EQ(two.counts.migration[k], 700u * 640u);
  EXPECT_GT(two.cycles, plain.cycles);
  ExpectAddsUp(w, two);
  EXPECT_EQ(Simulate(w, 1, machine).counts.migration[k], 0u);
  // Another scene's calibration: its sections are other work, nothing is charged.
  c->scene = "elsewhere";
  CalibrateFor(w, *c);
  EXPECT_EQ(c->release_cycles[k], 0u);
}

// The element level's take: between two whole transfers a worker runs in a row it finishes
// the receiver and takes the next, writing counters every worker shares. The calibration
// trace's gap there, less the 1-thread workload's, is charged to every take when P > 1
// (office-floor: 563 cycles on 2 threads against 128 on 1; its prediction -12.0 -> -7.0 %).
TEST(SimulateCalibration, ChargesWhatAnElementTakeCostsMoreWhenShared) {
  Synthetic s("element");
  for (int shot = 0; shot < 20; ++shot) s.Shot(shot, Equal(8, 1'000'000));
  const SimWorkload w = Workload(s.Make());
  EXPECT_EQ(w.take_gaps, 20 * 7);  // 7 gaps per shot; a barrier ends a run of transfers
  EXPECT_EQ(w.take_gap, 0);         // back to back
  std::vector<TraceEvent> w0, w1;
  for (int k = 0; k < 2; ++k) {
    uint64_t t = 1'000'000;
    for (int i = 0; i < 40; ++i) {
      TraceEvent e = MakeTraceEvent(TraceKind::kTransfer, 0, t, t, t + 1000, 1, i);
      e.worker = static_cast<uint16_t>(k);
      (k == 0 ? w0 : w1).push_back(e);
      t += 1500;  // 500 cycles from one transfer's end to the next one's start
    }
  }
  std::optional<SimCalibration> c = CalibrateOnTheSyntheticScene(w0, w1);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->take_gaps, 2 * 39);
  EXPECT_NEAR(c->take_gap, 500, 1e-9);
  CalibrateFor(w, *c);
  EXPECT_EQ(c->take_cycles, 500u);
  SimMachine machine;
  machine.take_cycles = c->take_cycles;
  // On 2 processors each takes 4 of a shot's 8 transfers: 4 takes' more per shot.
  const double more = Simulate(w, 2, machine).seconds - Simulate(w, 2, {}).seconds;
  EXPECT_NEAR(more, 20 * 4 * 500 / kHz, 0.01 * 20 * 4 * 500 / kHz);
  ExpectAddsUp(w, Simulate(w, 2, machine));
  // On 4, between 2 and 4 takes' more per shot on the slowest processor (3 here: the
  // processors do not take two transfers each).
  const double more4 = Simulate(w, 4, machine).seconds - Simulate(w, 4, {}).seconds;
  EXPECT_GE(more4, 20 * 2 * 500 / kHz * 0.99);
  EXPECT_LE(more4, 20 * 4 * 500 / kHz);
  ExpectAddsUp(w, Simulate(w, 4, machine));
  EXPECT_EQ(Simulate(w, 1, machine).seconds, Simulate(w, 1, {}).seconds);
  // Another scene's calibration: its gaps are other work, nothing is charged.
  c->scene = "elsewhere";
  CalibrateFor(w, *c);
  EXPECT_EQ(c->take_cycles, 0u);
}

// A worker leaving the protocol lock to wait for work does both in one step, as a condition
// variable does. Worker 0 releases at 10 and waits; worker 1 takes the lock at 15 and
// notifies. With the release costing 100 cycles on a shared machine, a release and a wait as
// two steps would put the wait at 110, after the notify: worker 0 would wait for ever (the
// naive emitter level on office-floor did, with the measured release cycles).
TEST(SimulateEngine, ReleasingAndWaitingIsOneStep) {
  struct Protocol : SimProtocol {
    void Start(SimEngine& e, int p) override {
      if (p == 0) {
        e.Acquire(p, 1, LockClass::kTaskManager);
        e.Compute(p, 10);
        e.Then(p, 1);
      } else {
        e.Compute(p, 15);
        e.Acquire(p, 1, LockClass::kTaskManager);
        e.Then(p, 2);
      }
    }
    void Call(SimEngine& e, int p, int tag, int64_t) override {
      if (tag == 1) {
        e.ReleaseAndWait(p, 1, LockClass::kTaskManager, 0);
        e.Then(p, 3);
      } else if (tag == 2) {
        e.NotifyAll(p, 0);
        e.Release(p, 1, LockClass::kTaskManager);
      } else {
        woken_at = e.now(p);
      }
    }
    uint64_t woken_at = 0;
  } protocol;
  SimMachine machine;
  machine.handoff_cycles = 5;
  machine.release_cycles[static_cast<int>(LockClass::kTaskManager)] = 100;
  SimEngine engine(2, machine, false);
  EXPECT_NO_THROW(engine.Run(protocol));
  EXPECT_EQ(protocol.woken_at, 110u);  // the notify (at 15) finds it waiting since its release
}

void WriteTraceFile(const Trace& t, const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  out << "HRADTRACE 1\n" << t.header.dump() << "\n";
  out.write(reinterpret_cast<const char*>(t.events.data()),
            static_cast<std::streamsize>(t.events.size() * sizeof(TraceEvent)));
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("hrad_simulate_test." + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SimulateCli, RoundTripAndBadTraces) {
  const fs::path dir = TempDir("cli");
  Synthetic s;
  for (int shot = 0; shot < 10; ++shot) s.Shot(shot, Equal(16, 1'000'000));
  const Trace t = s.Make();
  WriteTraceFile(t, dir / "t.trace");
  std::string why;
  const std::optional<Trace> back = ReadTrace((dir / "t.trace").string(), &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->header, t.header);
  ASSERT_EQ(back->events.size(), t.events.size());
  EXPECT_EQ(std::memcmp(back->events.data(), t.events.data(), t.events.size() * sizeof(TraceEvent)), 0);

  CommandRun r = Hrad("simulate " + (dir / "t.trace").string() + " --threads 1,4,16 --json " +
                      (dir / "s.json").string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const json out = ReadJson(dir / "s.json");
  EXPECT_EQ(out["simulated"], true);
  ASSERT_EQ(out["configurations"].size(), 3u);
  for (const json& c : out["configurations"]) {
    EXPECT_EQ(c["simulated"], true);
    EXPECT_NEAR(c["speedup_vs_one_thread"].get<double>(), c["threads"].get<double>(),
                0.01 * c["threads"].get<double>());
    EXPECT_NEAR(c["accounted_share"].get<double>(), 1.0, 1e-9);
  }
  EXPECT_NEAR(out["at_traced_threads"]["time_error"].get<double>(), 0.0, 1e-6);
  EXPECT_FALSE(out["model"]["leaves_out"].empty());

  const auto refused = [&](const std::string& args, const std::string& says) {
    const CommandRun bad = Hrad("simulate " + args + " --json " + (dir / "bad.json").string() + " -q");
    EXPECT_EQ(bad.status, 2) << args << "\n" << bad.output;
    EXPECT_NE(bad.output.find(says), std::string::npos) << args << "\n" << bad.output;
    EXPECT_FALSE(fs::exists(dir / "bad.json")) << args;
  };
  // Cut short, a foreign file, a corrupt header, a missing file.
  fs::copy_file(dir / "t.trace", dir / "cut.trace");
  fs::resize_file(dir / "cut.trace", fs::file_size(dir / "cut.trace") - 13);
  refused((dir / "cut.trace").string(), "cut short");
  refused((dir / "s.json").string(), "not an hrad trace");
  {
    std::ofstream o(dir / "corrupt.trace");
    o << "HRADTRACE 1\n{\"events\": 3, \"event_bytes\": 40, \"variant\n";
  }
  refused((dir / "corrupt.trace").string(), "bad header");
  refused((dir / "none.trace").string(), "cannot read");
  // Asked for what the trace cannot give.
  refused((dir / "t.trace").string() + " --queue naive", "record a trace with --queue naive");
  refused((dir / "t.trace").string() + " --variant emitter", "the trace ran transfer");
  refused((dir / "t.trace").string() + " --threads 0", "--threads");
  // A trace whose events break the protocol: the first selection's task-manager section
  // gone (its shot mark is the first event, the section's lock the second).
  Trace broken = t;
  ASSERT_EQ(broken.events[1].kind, TraceKind::kLock);
  broken.events.erase(broken.events.begin() + 1);
  broken.header["events"] = broken.events.size();
  broken.header["events_per_worker"] = {broken.events.size()};
  WriteTraceFile(broken, dir / "broken.trace");
  // Events no recorder writes: each refused with what is wrong, none read out of bounds.
  const auto corrupt = [&](const std::string& name, auto&& change, const std::string& says) {
    Trace c = t;
    change(c);
    WriteTraceFile(c, dir / (name + ".trace"));
    refused((dir / (name + ".trace")).string(), says);
  };
  corrupt("class", [](Trace& c) { c.events[1].code = 200; }, "lock class 200");
  corrupt("surface", [](Trace& c) { c.events[0].a = 4'000'000'000u; }, "surface 4000000000");
  corrupt("times", [](Trace& c) { c.events[1].mid = c.events[1].end + 1; }, "out of order");
  corrupt("kind", [](Trace& c) { c.events[2].kind = static_cast<TraceKind>(99); }, "unknown kind");
  corrupt("threads", [](Trace& c) { c.header["threads"] = 3; }, "3 threads and 1 workers");
  corrupt("workers", [](Trace& c) { c.header["events_per_worker"] = {~0ULL, 5}; }, "more than the events");
  corrupt("patches", [](Trace& c) { c.header["patches"] = -1; }, "not a scene's");
  // A huge mutex number is only a name: renumbered, it simulates.
  Trace huge = t;
  for (TraceEvent& e : huge.events)
    if (e.kind == TraceKind::kLock) e.a = 0xffffffffu;
  WriteTraceFile(huge, dir / "huge.trace");
  EXPECT_EQ(Hrad("simulate " + (dir / "huge.trace").string() + " --json " + (dir / "h.json").string() + " -q").status, 0);
  const CommandRun b = Hrad("simulate " + (dir / "broken.trace").string() + " --json " +
                            (dir / "bad.json").string() + " -q");
  EXPECT_EQ(b.status, 2) << b.output;
  EXPECT_NE(b.output.find("cannot simulate"), std::string::npos) << b.output;
}

// Real runs: replayed at the thread count they were traced on, the simulation is the run.
struct RealCase {
  const char* name;
  const char* args;
  int threads;
  double tolerance;  // on the simulated time against the measured wall
};

class SimulateReal : public ::testing::TestWithParam<RealCase> {};

TEST_P(SimulateReal, ReplaysItsOwnRun) {
  const RealCase& c = GetParam();
  const fs::path dir = TempDir(c.name);
  CommandRun r = Hrad(std::string("solve office-room --order 1 --epsilon 1e-2 --convergence 0.9 ") +
                      c.args + " --threads " + std::to_string(c.threads) + " --trace " +
                      (dir / "t.trace").string() + " --json " + (dir / "run.json").string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  r = Hrad("simulate " + (dir / "t.trace").string() + " --threads 1,2,8 --json " +
           (dir / "s.json").string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const json run = ReadJson(dir / "run.json"), sim = ReadJson(dir / "s.json");
  const json& at = sim["at_traced_threads"];
  EXPECT_NEAR(at["simulated_seconds"].get<double>() / run["stats"]["wall_seconds"].get<double>(), 1.0,
              c.tolerance)
      << at.dump();
  for (const json& conf : sim["configurations"]) {
    EXPECT_NEAR(conf["accounted_share"].get<double>(), 1.0, 1e-9) << conf.dump();
    EXPECT_EQ(conf["shots"], run["stats"]["shooting_iterations"]) << conf.dump();
  }
  if (c.threads == 1 && std::string(c.name).rfind("transfer", 0) == 0) {
    // On one processor every task-manager section happens as traced: the same count. With
    // batches too, where their sizes are the queue's alone (grain 1e6: half a fair share, at
    // most 256). At other grains the sizes follow measured costs, which a run beside other
    // tests measures otherwise than its replay (1.7 x the replay's sections seen; at grain
    // 1000, 11 % fewer): no count is checked there.
    int64_t traced = -1;
    for (const json& l : run["locks"])
      if (l["class"] == "task_manager") traced = l["acquisitions"];
    const int64_t simulated =
        sim["configurations"][0]["locks"]["task_manager"]["acquisitions"].get<int64_t>();
    if (run["config"]["task_batches"] != true || run["config"]["lures"] != true ||
        run["config"]["task_batch_grain"].get<double>() >= 1e6) {
      EXPECT_EQ(simulated, traced);
    }
    EXPECT_EQ(sim["configurations"][0]["transfers"], run["stats"]["transfers"]);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, SimulateReal,
    ::testing::Values(RealCase{"transfer_optimized_1", "--variant transfer", 1, 0.02},
                      RealCase{"transfer_naive_1", "--variant transfer --queue naive", 1, 0.02},
                      RealCase{"transfer_no_lures_1", "--variant transfer --lures off", 1, 0.02},
                      RealCase{"transfer_unbatched_1", "--variant transfer --batches off", 1, 0.02},
                      RealCase{"transfer_grain_1", "--variant transfer --batch-grain 1e6", 1, 0.02},
                      RealCase{"transfer_unbatched_2", "--variant transfer --batches off", 2, 0.15},
                      RealCase{"emitter_1", "--variant emitter", 1, 0.02},
                      RealCase{"element_1", "--variant element", 1, 0.02},
                      RealCase{"transfer_2", "--variant transfer", 2, 0.15},
                      RealCase{"emitter_2", "--variant emitter", 2, 0.15}),
    [](const ::testing::TestParamInfo<RealCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace hrad
