// `hrad solve … --trace FILE` adds up to the run's own counters, for every variant: per
// worker its recorded phases and transfers span their cycles (plus at most the waits and
// copies inside them), one lock event per acquisition with exactly the hold cycles the
// counters have, one transfer event per transfer, a phase never cut where a nested scope of
// the same phase begins, idle at least the idle cycles; a shot's
// selection and finish pair up; a cut or foreign file is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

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

struct Case {
  const char* name;
  const char* args;
};

class TraceAddsUp : public ::testing::TestWithParam<Case> {};

TEST_P(TraceAddsUp, ToTheRunsCounters) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / (std::string("hrad_trace_test.") + GetParam().name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string trace_path = (dir / "run.trace").string();
  const CommandRun r = Hrad(std::string("solve office-room --order 1 --epsilon 1e-2 "
                                        "--convergence 0.8 ") +
                            GetParam().args + " --json " + (dir / "run.json").string() +
                            " --trace " + trace_path + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  const json result = ReadJson(dir / "run.json");
  std::string why;
  const std::optional<Trace> t = ReadTrace(trace_path, &why);
  ASSERT_TRUE(t) << why;
  const int threads = result["threads"].size();
  ASSERT_EQ(t->header["workers"], threads);
  EXPECT_EQ(result["trace"]["events"], t->events.size());
  EXPECT_EQ(t->header["events"], t->events.size());

  // Per worker: the recorded phases (all but scheduling and transfer), transfer spans, the
  // waits, locks.
  std::vector<std::map<int, uint64_t>> phase_span(threads);
  std::vector<uint64_t> transfer_span(threads, 0), lock_wait(threads, 0), idle(threads, 0),
      first(threads, UINT64_MAX), last(threads, 0);
  std::map<int, uint64_t> acquisitions, hold;
  int64_t transfers = 0;
  std::map<uint32_t, int> shots_open;
  // A phase is one event from entering it to leaving it: a scope nested in one of its own
  // phase (push/pull inside a receiver's release) does not cut it in pieces.
  std::vector<std::map<int, uint64_t>> phase_end(threads);
  int64_t phase_cut = 0;
  for (const TraceEvent& e : t->events) {
    ASSERT_LT(e.worker, threads);
    ASSERT_LE(e.start, e.end);
    first[e.worker] = std::min(first[e.worker], e.start);
    last[e.worker] = std::max(last[e.worker], e.end);
    switch (e.kind) {
      case TraceKind::kPhase:
        EXPECT_NE(e.code, static_cast<uint8_t>(Phase::kScheduling));
        EXPECT_NE(e.code, static_cast<uint8_t>(Phase::kTransfer));
        phase_span[e.worker][e.code] += e.end - e.start;
        if (phase_end[e.worker].count(e.code) && phase_end[e.worker][e.code] == e.start) ++phase_cut;
        phase_end[e.worker][e.code] = e.end;
        break;
      case TraceKind::kLock:
        ASSERT_LE(e.start, e.mid);
        ASSERT_LE(e.mid, e.end);
        ++acquisitions[e.code];
        hold[e.code] += e.end - e.mid;
        lock_wait[e.worker] += e.mid - e.start;
        EXPECT_GT(e.a, 0u) << "a traced mutex has a number";
        break;
      case TraceKind::kIdle:
        idle[e.worker] += e.end - e.start;
        break;
      case TraceKind::kTransfer:
        transfers += e.code != 2;
        transfer_span[e.worker] += e.end - e.start;
        break;
      case TraceKind::kShot:
        shots_open[e.a] += e.code == 0 ? 1 : -1;
        break;
      default:
        break;
    }
  }
  for (int w = 0; w < threads; ++w) {
    const json& c = result["threads"][w];
    const double clock = c["busy_cycles"].get<double>() + c["idle_task_cycles"].get<double>();
    // Recording an event costs cycles the counters charge to the phase it happens in (a
    // transfer's own event is written after its end is read): up to 500 cycles an event, and
    // a new 8 MiB chunk's first touch (page faults and zeroing, a few ms on a loaded VM: the
    // stealing case once fell 2.2 M cycles short with 500 an event alone).
    const double events = t->header["events_per_worker"][w].get<double>();
    const double chunks = std::ceil(events * sizeof(TraceEvent) / (8.0 * (1 << 20)));
    const double slack = 1e-3 * clock + 1e5 + 500.0 * events + 2.5e7 * chunks;
    auto phase = [&](Phase p) { return c["phase_cycles"][PhaseName(p)].get<double>(); };
    // Every event lies within the worker's clock.
    EXPECT_LE(static_cast<double>(last[w] - first[w]),
              clock + c["idle_barrier_cycles"].get<double>() + 1)
        << "worker " << w;
    // A recorded phase's spans are its cycles plus the waits inside them, at most.
    const double waits = static_cast<double>(lock_wait[w]) + c["idle_task_cycles"].get<double>();
    for (Phase p : {Phase::kReceivers, Phase::kCopy, Phase::kLureMerge, Phase::kPushPull}) {
      const double spans = static_cast<double>(phase_span[w][static_cast<int>(p)]);
      EXPECT_GE(spans + slack, phase(p)) << "worker " << w << ", " << PhaseName(p);
      EXPECT_LE(spans, phase(p) + waits + slack) << "worker " << w << ", " << PhaseName(p);
    }
    // Transfers: their cycles, and at most the copies and waits made inside them besides.
    const double spans = static_cast<double>(transfer_span[w]);
    EXPECT_GE(spans + slack, phase(Phase::kTransfer)) << "worker " << w;
    EXPECT_LE(spans, phase(Phase::kTransfer) + phase(Phase::kCopy) + waits + slack)
        << "worker " << w;
    EXPECT_GE(static_cast<double>(idle[w]), c["idle_task_cycles"].get<double>()) << "worker " << w;
  }
  for (const json& l : result["locks"]) {
    int code = -1;
    for (int k = 0; k < kLockClasses; ++k)
      if (l["class"] == LockClassName(static_cast<LockClass>(k))) code = k;
    ASSERT_GE(code, 0) << l.dump();
    EXPECT_EQ(acquisitions[code], l["acquisitions"].get<uint64_t>()) << l.dump();
    EXPECT_EQ(hold[code], l["hold_cycles"].get<uint64_t>()) << l.dump();
  }
  EXPECT_EQ(transfers, result["stats"]["transfers"].get<int64_t>());
  EXPECT_EQ(phase_cut, 0) << "phase events that begin where one of the same phase ended";
  for (const auto& [emitter, open] : shots_open)
    EXPECT_EQ(open, 0) << "emitter " << emitter << ": selections and finishes do not pair up";

  // A cut file, and a file of something else, are refused with a reason.
  const std::string cut = (dir / "cut.trace").string();
  fs::copy_file(trace_path, cut);
  fs::resize_file(cut, fs::file_size(cut) - 7);
  EXPECT_FALSE(ReadTrace(cut, &why));
  EXPECT_NE(why.find("cut short"), std::string::npos) << why;
  EXPECT_FALSE(ReadTrace((dir / "run.json").string(), &why));
  EXPECT_NE(why.find("not an hrad trace"), std::string::npos) << why;
}

// A worker's buffer holds 24-byte records (kind, code and flag in the start's top bits, mid
// and end as offsets); the file gets back every event exactly, with its worker: events too
// large for a record (a wait of 2^32 cycles, a start past 2^56, a code past 7) in three,
// kept in one chunk even with one or two records left in it; a try_lock's flag; more events
// than one chunk holds.
TEST(Trace, BuffersGiveBackEveryEventExactly) {
  trace::Start(uint64_t{1} << 30);
  TraceBuffer* b = trace::NewBuffer(3);
  ASSERT_NE(b, nullptr);
  constexpr size_t kPerChunk = (size_t{8} << 20) / sizeof(RecordedEvent);
  std::vector<TraceEvent> want;
  uint64_t t = 5'000'000'000'000;
  size_t used = 0;  // records in the buffer's last chunk, as it places them
  int at_edge = 0;  // extended events placed with one or two records left
  for (size_t i = 0; i < 2 * kPerChunk + 1000; ++i) {
    const size_t left = kPerChunk - used;
    const bool edge = (left == 1 || left == 2) && at_edge < 2;
    const bool long_wait = edge || i % 100'000 == 7;
    const uint64_t wait = long_wait ? (uint64_t{5} << 30) + i : i % 1000;
    TraceEvent e = MakeTraceEvent(i % 3 == 0 ? TraceKind::kLock : TraceKind::kTransfer,
                                  static_cast<uint8_t>(i % 5), t, t + wait, t + wait + 17,
                                  static_cast<uint32_t>(i), static_cast<uint32_t>(i * 7));
    e.reserved = i % 11 == 0 ? 1 : 0;
    if (i == 12) e.code = 9;
    if (i == 13) e.start = e.mid = e.end = uint64_t{1} << 57;
    const size_t n = RecordedEvent::Records(e);
    EXPECT_EQ(n, long_wait || i == 12 || i == 13 ? 3u : 1u) << i;
    at_edge += edge;
    if (used + n > kPerChunk) used = 0;
    used += n;
    b->Add(e);
    e.worker = 3;
    want.push_back(e);
    t += wait + 20;
  }
  EXPECT_EQ(at_edge, 2);
  const std::vector<std::unique_ptr<TraceBuffer>> buffers = trace::Stop();
  ASSERT_EQ(buffers.size(), 1u);
  EXPECT_EQ(buffers[0]->size(), want.size());
  EXPECT_EQ(buffers[0]->dropped(), 0u);
  const fs::path path = fs::path(::testing::TempDir()) / "hrad_trace_test.buffers.trace";
  {
    std::ofstream out(path, std::ios::binary);
    WriteTrace(out, buffers, json{{"variant", "sequential"}, {"threads", 1}});
  }
  std::string why;
  const std::optional<Trace> back = ReadTrace(path.string(), &why);
  ASSERT_TRUE(back) << why;
  ASSERT_EQ(back->events.size(), want.size());
  EXPECT_EQ(back->header["events"], want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    const TraceEvent& g = back->events[i];
    const TraceEvent& w = want[i];
    ASSERT_TRUE(g.start == w.start && g.mid == w.mid && g.end == w.end && g.a == w.a &&
                g.b == w.b && g.kind == w.kind && g.code == w.code && g.worker == w.worker &&
                g.reserved == w.reserved)
        << "event " << i << ": start " << g.start << " mid " << g.mid << " want " << w.start
        << ", " << w.mid;
  }
}

// Past its memory limit a trace keeps what fits, counts the rest as dropped, says so, and is
// still a whole, readable file.
TEST(Trace, ALimitCutsItShortAndSaysSo) {
  const fs::path dir = fs::path(::testing::TempDir()) / "hrad_trace_test.limit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string trace_path = (dir / "run.trace").string();
  const CommandRun r = Hrad("solve office-room --order 1 --epsilon 1e-2 --convergence 0.8 "
                            "--variant transfer --threads 2 --trace-max-mib 8 --json " +
                            (dir / "run.json").string() + " --trace " + trace_path);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("the trace reached its memory limit (8 MiB"), std::string::npos)
      << r.output;
  const json result = ReadJson(dir / "run.json");
  EXPECT_GT(result["trace"]["dropped_events"].get<uint64_t>(), 0u);
  std::string why;
  const std::optional<Trace> t = ReadTrace(trace_path, &why);
  ASSERT_TRUE(t) << why;
  EXPECT_EQ(t->header["complete"], false);
  EXPECT_EQ(t->header["dropped_events"], result["trace"]["dropped_events"]);
  // One 8 MiB chunk of recorded events at most, over both workers.
  EXPECT_LE(t->events.size() * sizeof(RecordedEvent), size_t{8} << 20);
  EXPECT_GT(t->events.size(), 0u);
  EXPECT_EQ(Hrad("solve cornell --trace " + trace_path + " --trace-max-mib -1").status, 2);
}

INSTANTIATE_TEST_SUITE_P(Variants, TraceAddsUp,
                         ::testing::Values(Case{"sequential", "--variant sequential"},
                                           Case{"transfer", "--variant transfer --threads 2"},
                                           Case{"emitter", "--variant emitter --threads 2"},
                                           Case{"element", "--variant element --threads 2"},
                                           Case{"stealing",
                                                "--variant transfer --threads 2 "
                                                "--scheduler stealing"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace hrad
