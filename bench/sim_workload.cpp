// A trace cut into the pieces of its variant's protocol: see sim_workload.h.
#include "bench/sim_workload.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "bench/sim_trace.h"
#include "solver/sync.h"

namespace hrad {
namespace {

constexpr uint8_t kTaskManagerClass = static_cast<uint8_t>(LockClass::kTaskManager);
constexpr uint8_t kSortedListClass = static_cast<uint8_t>(LockClass::kSortedList);

using Bad = SimTraceError;

// One worker's events as a line of steps on its own clock with every wait cut out: lock
// waits [request, acquired), idle waits and the barrier; each step handed to `emit` in
// order (a line is several times its trace's size: it is never held whole). Raw TSC stays
// on the marks.
struct Span {
  uint64_t first = 0, last = 0;  // raw TSC of the worker's first and last event
};

// Mutexes renumbered densely (class, traced number) -> 1, 2, …: a corrupt number cannot make
// the simulator's tables huge.
class MutexNumbers {
 public:
  uint32_t operator()(uint8_t c, uint32_t a) {
    const auto [it, added] = ids_.try_emplace((uint64_t{c} << 32) | a, static_cast<uint32_t>(ids_.size() + 1));
    return it->second;
  }

 private:
  std::unordered_map<uint64_t, uint32_t> ids_;
};

// Refuses an event no recorder writes: an unknown kind or lock class, times out of order, a
// surface number past the scene's.
void Check(const TraceEvent& e, size_t index, int patches) {
  const auto bad = [&](const std::string& what) {
    throw Bad("event " + std::to_string(index) + ": " + what);
  };
  if (e.kind < TraceKind::kPhase || e.kind > TraceKind::kBarrier)
    bad("unknown kind " + std::to_string(static_cast<int>(e.kind)));
  if (!(e.start <= e.mid && e.mid <= e.end)) bad("start, mid, end out of order");
  if (e.kind == TraceKind::kLock && e.code >= kLockClasses)
    bad("lock class " + std::to_string(e.code) + " (there are " + std::to_string(kLockClasses) + ")");
  if (e.kind == TraceKind::kPhase && e.code >= kPhases) bad("phase " + std::to_string(e.code));
  const bool patch_a = e.kind == TraceKind::kTransfer || e.kind == TraceKind::kShot || e.kind == TraceKind::kLure;
  const bool patch_b = e.kind == TraceKind::kTransfer || e.kind == TraceKind::kLure;
  if ((patch_a && e.a >= static_cast<uint32_t>(patches)) || (patch_b && e.b >= static_cast<uint32_t>(patches)))
    bad("surface " + std::to_string(std::max(e.a, e.b)) + " in a scene of " + std::to_string(patches));
}

template <class Emit>
Span MakeTimeline(const TraceEvent* ev, size_t n, MutexNumbers& number, Emit&& emit) {
  Span line;
  if (n == 0) return line;
  const OwnClock own(ev, n);
  // Points (an event's start or end): releases before marks before acquisitions at one
  // instant. 16 bytes each: a trace can hold tens of millions of events.
  struct Point {
    uint64_t t;
    uint32_t event;
    uint8_t order;  // 0 a release, 1 a mark, 2 an acquisition
    uint8_t end;    // the event's end (a release, or the end of a phase or transfer); 2 a
                    // lock held for no cycle: acquired and released at once
  };
  std::vector<Point> points;
  points.reserve(2 * n);
  line.first = ~0ULL;
  for (size_t i = 0; i < n; ++i) {
    const TraceEvent& e = ev[i];
    const uint32_t k = static_cast<uint32_t>(i);
    line.first = std::min(line.first, e.start);
    line.last = std::max(line.last, e.end);
    switch (e.kind) {
      case TraceKind::kLock:
        if (e.mid == e.end) {
          points.push_back({e.mid, k, 0, 2});
          break;
        }
        points.push_back({e.mid, k, 2, 0});
        points.push_back({e.end, k, 0, 1});
        break;
      case TraceKind::kPhase:
        if (e.code != static_cast<uint8_t>(Phase::kReceivers)) break;
        [[fallthrough]];
      case TraceKind::kTransfer:
        points.push_back({e.start, k, 1, 0});
        points.push_back({e.end, k, 1, 1});
        break;
      case TraceKind::kShot:
      case TraceKind::kLure:
      case TraceKind::kIdle:
        points.push_back({e.start, k, 1, 0});
        break;
      case TraceKind::kBarrier:
        break;
    }
  }
  std::stable_sort(points.begin(), points.end(), [](const Point& x, const Point& y) {
    return x.t != y.t ? x.t < y.t : x.order < y.order;
  });
  uint64_t clock = own(line.first);
  for (const Point& p : points) {
    const uint64_t at = own(p.t);
    if (at > clock) emit(SimOp{SimOpKind::kCompute, 0, 0, 0, 0, 0, at - clock});
    clock = std::max(clock, at);
    const TraceEvent& e = ev[p.event];
    SimOp op;
    if (e.kind == TraceKind::kLock) {
      op.lock_class = e.code;
      op.mutex = number(e.code, e.a);
      op.mark = e.reserved & 1;  // on an acquisition: taken by try_lock
      op.kind = p.end == 1 ? SimOpKind::kRelease : SimOpKind::kAcquire;
      if (p.end == 2) {
        emit(op);
        op.kind = SimOpKind::kRelease;
      }
    } else {
      op.kind = SimOpKind::kMark;
      op.mark = static_cast<uint8_t>(e.kind);
      op.code = p.end ? static_cast<uint8_t>(e.code | 0x80) : e.code;  // 0x80: the end
      op.mutex = e.a, op.b = e.b;
      op.cycles = p.end ? e.end : e.start;
    }
    emit(op);
  }
  return line;
}

bool IsMark(const SimOp& op, TraceKind kind) {
  return op.kind == SimOpKind::kMark && op.mark == static_cast<uint8_t>(kind);
}

// A worker's line cut at its task-manager sections: gap, section, gap, section, …
struct Piece {
  bool section = false;
  SimOps ops;  // without the section's own acquire and release
  // Every selection in it, (emitter, raw TSC, index in ops): without lures one section can
  // select again when the first shot's transfers may not be taken yet.
  std::vector<std::tuple<int, uint64_t, size_t>> shots;
  bool nested = false;  // a lock taken inside (a section's merge of pending lures)
  int finish = -1;      // the emitter finished in it (code 1)
  uint64_t finish_at = 0;
  // Its whole transfers (a batch has several): emitter, receiver, raw TSC of the start, and
  // where in ops the transfer's own steps begin (before the locks it holds at its start).
  struct Transfer {
    int emitter = -1, receiver = -1;
    uint64_t at = 0;
    size_t from = 0;
  };
  std::vector<Transfer> transfers;
  bool receivers = false;  // a receivers phase inside
};

class PieceCutter {
 public:
  PieceCutter() : pieces_(1) {}
  void Add(const SimOp& op) {
    const bool tm = (op.kind == SimOpKind::kAcquire || op.kind == SimOpKind::kRelease) &&
                    op.lock_class == kTaskManagerClass;
    if (tm && op.kind == SimOpKind::kAcquire) {
      if (depth_++ == 0) {
        Close();
        pieces_.back().section = true;
        return;
      }
    } else if (tm && op.kind == SimOpKind::kRelease) {
      if (depth_ == 0) throw Bad("a task-manager release without its acquisition");
      if (--depth_ == 0) {
        Close();
        return;
      }
    }
    Piece& p = pieces_.back();
    if (op.kind == SimOpKind::kAcquire) {
      p.nested = true;
      held_.push_back({op.mutex, p.ops.size()});
    } else if (op.kind == SimOpKind::kRelease) {
      for (size_t k = held_.size(); k-- > 0;)
        if (held_[k].first == op.mutex) {
          held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(k));
          break;
        }
    }
    if (IsMark(op, TraceKind::kShot)) {
      if (op.code == 0) p.shots.push_back({static_cast<int>(op.mutex), op.cycles, p.ops.size()});
      if (op.code == 1 && p.finish < 0) p.finish = static_cast<int>(op.mutex), p.finish_at = op.cycles;
    } else if (IsMark(op, TraceKind::kTransfer) && op.code == 0) {
      // It begins at its mark, or earlier at the acquisition of a lock it holds (its
      // receiver's): a batch's transfers are cut there, each with its own lock pairs.
      size_t from = p.ops.size();
      for (const auto& [mutex, at] : held_) from = std::min(from, at);
      p.transfers.push_back({static_cast<int>(op.mutex), static_cast<int>(op.b), op.cycles, from});
    } else if (IsMark(op, TraceKind::kPhase)) {
      p.receivers = true;
    }
    p.ops.push_back(op);
  }
  std::vector<Piece> Take() {
    pieces_.back().ops.shrink_to_fit();
    return std::move(pieces_);
  }

 private:
  void Close() {
    pieces_.back().ops.shrink_to_fit();
    pieces_.emplace_back();
    held_.clear();
  }
  std::vector<Piece> pieces_;
  std::vector<std::pair<uint32_t, size_t>> held_;  // locks held in the open piece: (mutex, index)
  int depth_ = 0;
};

// The shots of a run in the order selected (shot marks of code 0 on every worker), and
// which of them an emitter's event at raw time t belongs to.
class ShotIndex {
 public:
  void Add(int emitter, uint64_t at) { begins_.push_back({at, emitter}); }
  void Done() {
    std::sort(begins_.begin(), begins_.end());
    for (size_t i = 0; i < begins_.size(); ++i)
      by_emitter_[begins_[i].second].push_back({begins_[i].first, static_cast<int>(i)});
  }
  size_t size() const { return begins_.size(); }
  int emitter(size_t i) const { return begins_[i].second; }
  // The last shot of `emitter` selected at or before t.
  int Find(int emitter, uint64_t t) const {
    const auto it = by_emitter_.find(emitter);
    if (it == by_emitter_.end()) return -1;
    const auto& v = it->second;
    const auto at = std::upper_bound(v.begin(), v.end(), std::make_pair(t, 1 << 30));
    return at == v.begin() ? -1 : std::prev(at)->second;
  }

 private:
  std::vector<std::pair<uint64_t, int>> begins_;
  std::map<int, std::vector<std::pair<uint64_t, int>>> by_emitter_;
};

void Append(SimOps& to, const SimOps& from) { to.insert(to.end(), from.begin(), from.end()); }

// Transfer and emitter variants: every worker's pieces joined into the run's shots.
void AssembleSections(SimWorkload& w, std::vector<std::vector<Piece>>& pieces) {
  ShotIndex index;
  for (const std::vector<Piece>& list : pieces)
    for (const Piece& p : list)
      if (p.section)
        for (const auto& [emitter, at, unused] : p.shots) index.Add(emitter, at);
  index.Done();
  w.shots.resize(index.size());
  for (size_t i = 0; i < index.size(); ++i) w.shots[i].emitter = index.emitter(i);
  std::vector<std::vector<std::pair<uint64_t, SimTransfer>>> taken(index.size());
  uint64_t plain = 0, plain_count = 0, tail = 0;
  int64_t tasks = 0;
  const bool emitter_level = w.variant == "emitter";
  for (std::vector<Piece>& list : pieces) {
    for (size_t i = 0; i < list.size(); ++i) {
      Piece& p = list[i];
      if (p.section) {
        if (!p.shots.empty()) {
          // Each selection's share of the section: from its mark to the next one's.
          for (size_t k = 0; k + 1 < p.shots.size(); ++k) {
            const auto& [emitter, at, from] = p.shots[k];
            const size_t begin = k == 0 ? 0 : from, end = std::get<2>(p.shots[k + 1]);
            w.shots[index.Find(emitter, at)].select.assign(p.ops.begin() + begin, p.ops.begin() + end);
          }
          const auto& [emitter, at, from] = p.shots.back();
          SimShot& shot = w.shots[index.Find(emitter, at)];
          if (p.shots.size() > 1) p.ops.erase(p.ops.begin(), p.ops.begin() + from);
          shot.select = std::move(p.ops);
          // What follows the selection: the whole shot (emitter level), or the receivers
          // found outside the lock (transfer level with lures; without, they are inside).
          if (i + 1 < list.size() && !list[i + 1].section) {
            Piece& next = list[i + 1];
            if (emitter_level) {
              shot.body = std::move(next.ops);
              ++i, ++tasks;
            } else if (w.lures && next.receivers && next.transfers.empty() && next.finish < 0) {
              shot.receivers = std::move(next.ops);
              ++i;
            }
          }
        } else if (p.nested) {
          // Merging pending lures with the run otherwise idle: serial work.
          w.serial_cycles += ComputeCycles(p.ops);
        } else {
          plain += ComputeCycles(p.ops), ++plain_count;
        }
        continue;
      }
      if (!emitter_level && !p.transfers.empty()) {
        // One visit's transfers: each its stretch of the piece (the first from its start,
        // the last to its end).
        for (size_t k = 0; k < p.transfers.size(); ++k) {
          const Piece::Transfer& t = p.transfers[k];
          const int s = index.Find(t.emitter, t.at);
          if (s < 0) throw Bad("a transfer from emitter " + std::to_string(t.emitter) +
                               " before its selection");
          if (k > 0 && t.from <= p.transfers[k - 1].from)
            throw Bad("a lock held from one transfer of a batch into the next");
          SimTransfer one{t.receiver, {}};
          if (p.transfers.size() == 1) {
            one.body = std::move(p.ops);
          } else {
            const size_t from = k == 0 ? 0 : t.from;
            const size_t to = k + 1 < p.transfers.size() ? p.transfers[k + 1].from : p.ops.size();
            one.body.assign(p.ops.begin() + static_cast<std::ptrdiff_t>(from),
                            p.ops.begin() + static_cast<std::ptrdiff_t>(to));
          }
          taken[s].push_back({t.at, std::move(one)});
        }
        ++tasks;  // a visit: the loop's own work outside the pieces is per visit
      } else if (!emitter_level && p.finish >= 0) {
        const int s = index.Find(p.finish, p.finish_at);
        if (s < 0) throw Bad("emitter " + std::to_string(p.finish) + " finished, never selected");
        Append(w.shots[s].finish, p.ops);
      } else {
        tail += ComputeCycles(p.ops);
      }
    }
    list.clear();
    list.shrink_to_fit();
  }
  for (size_t s = 0; s < taken.size(); ++s) {
    std::stable_sort(taken[s].begin(), taken[s].end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto& t : taken[s]) w.shots[s].transfers.push_back(std::move(t.second));
  }
  w.section_cycles = plain_count > 0 ? plain / plain_count : 0;
  w.tail_cycles = tasks > 0 ? tail / static_cast<uint64_t>(tasks) : 0;
}

// Element level, from one worker: per shot three stretches between its barriers (idle
// marks): advance (choosing the emitter), plan (its receivers and their order), and its
// transfers, each up to the next (the receiver's push/pull and key with it).
void AssembleElement(SimWorkload& w, const SimOps& line) {
  std::vector<SimOps> groups(1);
  for (const SimOp& op : line) {
    if (IsMark(op, TraceKind::kIdle)) {
      groups.emplace_back();
      continue;
    }
    groups.back().push_back(op);
  }
  if (groups.size() < 2 || groups.size() % 3 != 2)
    throw Bad("the element level's barriers (" + std::to_string(groups.size() - 1) +
              ") are not three per shot plus one");
  const size_t shots = (groups.size() - 2) / 3;
  uint64_t tail = 0;
  int64_t tasks = 0;
  for (size_t s = 0; s < shots; ++s) {
    SimShot shot;
    shot.advance = std::move(groups[3 * s]);
    // Culling inside the plan: on one worker the receivers phase has three stretches
    // (Solver::ShotReceivers): making the rays, tracing them and collecting what they met.
    // Only the tracing is shared in blocks on more workers; worker 0 makes the rays before
    // and collects after (element_level.cpp), so those two stay serial with the plan (all
    // three shared, office-floor's 2-thread element level was simulated 22 % fast: the
    // collection is a third of the phase). Without culling rays the phase is one serial
    // stretch (the facing receivers listed).
    const SimOps& plan = groups[3 * s + 1];
    int stretches = 0;
    for (const SimOp& op : plan)
      stretches += IsMark(op, TraceKind::kPhase) && !(op.code & 0x80) &&
                   (op.code & 0x7f) == static_cast<uint8_t>(Phase::kReceivers);
    int stretch = 0;
    bool in_receivers = false;
    for (const SimOp& op : plan) {
      if (IsMark(op, TraceKind::kPhase)) {
        in_receivers = !(op.code & 0x80) && (op.code & 0x7f) == static_cast<uint8_t>(Phase::kReceivers);
        stretch += in_receivers;
      }
      if (in_receivers && stretches == 3 && stretch == 2 && op.kind == SimOpKind::kCompute)
        shot.culling_cycles += op.cycles;
      else
        shot.plan.push_back(op);
    }
    const SimOps& body = groups[3 * s + 2];
    SimTransfer* current = nullptr;
    for (const SimOp& op : body) {
      if (IsMark(op, TraceKind::kTransfer) && op.code == 0) {
        shot.emitter = static_cast<int>(op.mutex);
        shot.transfers.push_back({static_cast<int>(op.b), {}});
        current = &shot.transfers.back();
      }
      (current ? current->body : shot.body).push_back(op);
    }
    tasks += static_cast<int64_t>(shot.transfers.size());
    w.shots.push_back(std::move(shot));
  }
  for (size_t g = 3 * shots; g < groups.size(); ++g) tail += ComputeCycles(groups[g]);
  w.serial_cycles += tail;  // the last advance (it finds the run converged)
}

// A naive trace simulated with the optimized list: its sorted-list sections go (the
// optimized list's update is one atomic store and takes no lock).
int64_t DropSortedList(SimOps& ops) {
  int64_t dropped = 0;
  SimOps kept;
  kept.reserve(ops.size());
  int depth = 0;
  for (const SimOp& op : ops) {
    const bool sl = (op.kind == SimOpKind::kAcquire || op.kind == SimOpKind::kRelease) &&
                    op.lock_class == kSortedListClass;
    if (sl && op.kind == SimOpKind::kAcquire) {
      ++depth;
      ++dropped;
      continue;
    }
    if (sl && op.kind == SimOpKind::kRelease) {
      depth = std::max(0, depth - 1);
      continue;
    }
    if (depth > 0 && op.kind == SimOpKind::kCompute) continue;
    kept.push_back(op);
  }
  ops.swap(kept);
  return dropped;
}

}  // namespace

uint64_t ComputeCycles(const SimOps& ops) {
  uint64_t c = 0;
  for (const SimOp& op : ops)
    if (op.kind == SimOpKind::kCompute) c += op.cycles;
  return c;
}

std::optional<SimWorkload> ExtractWorkload(const Trace& trace, const std::string& queue,
                                           std::string* why) {
  const nlohmann::json& h = trace.header;
  SimWorkload w;
  try {
    if (!h.value("complete", false))
      throw Bad("the trace is cut short (it reached --trace-max-mib): record it again with more");
    if (!h.contains("options"))
      throw Bad("the trace has no mechanisms in its header (recorded by an older hrad): record "
                "it again");
    w.variant = h.value("variant", "");
    w.scene = h.value("scene", "");
    w.traced_threads = h.value("threads", 1);
    w.patches = h.value("patches", 0);
    if (w.patches < 1 || w.patches > 100'000'000)
      throw Bad("the header's patches (" + std::to_string(w.patches) + ") is not a scene's");
    w.cycles_per_second = h.value("cycles_per_second", 0.0);
    w.measured_wall_seconds = h.value("wall_seconds", 0.0);
    w.measured = h.value("accounting", nlohmann::json::object());
    const nlohmann::json& o = h["options"];
    w.queue = o.value("queue", "");
    w.lures = o.value("lures", true);
    w.batches = o.value("task_batches", false);  // traces before batches: one per visit
    w.batch_grain = o.value("task_batch_grain", kTaskBatchGrain);
    w.scheduler = o.value("scheduler", "");
    w.arena = o.value("arena", "");
    w.traced_queue = w.queue;
    w.hrad_version = h.value("hrad_version", "");
    if (w.variant != "transfer" && w.variant != "emitter" && w.variant != "element")
      throw Bad("a trace of variant '" + w.variant +
                "': hrad simulate models transfer, emitter and element");
    if (w.variant == "transfer" && w.scheduler != "paper")
      throw Bad("a trace of scheduler '" + w.scheduler +
                "': the transfer level is modelled with the paper's task manager only");
    if (w.variant == "element" && w.traced_threads != 1)
      throw Bad("an element-level trace on " + std::to_string(w.traced_threads) +
                " threads: the element level is simulated from a 1-thread trace");
    if (!(w.cycles_per_second > 0)) throw Bad("no TSC rate in the header");
    if (!queue.empty() && queue != w.queue) {
      if (w.queue == "optimized")
        throw Bad("the trace ran the optimized sorted list, which takes no lock: its naive "
                  "sections were never recorded; record a trace with --queue naive");
      if (queue != "optimized") throw Bad("--queue must be naive or optimized, not " + queue);
    }
    // Each worker's events are contiguous in the file; each becomes its line and then its
    // pieces, one worker at a time (the lines are several times the trace's size).
    const std::vector<uint64_t> per_worker = EventsPerWorker(trace);
    if (w.traced_threads != static_cast<int>(per_worker.size()))
      throw Bad("the header says " + std::to_string(w.traced_threads) + " threads and " +
                std::to_string(per_worker.size()) + " workers");
    // Every event checked, once, before anything indexes by its fields; the exclusive holds,
    // as the calibration measures them.
    std::array<double, kLockClasses> held{}, after{};
    for (size_t k = 0, at = 0; k < per_worker.size(); at += per_worker[k], ++k) {
      const TraceEvent* ev = trace.events.data() + at;
      for (size_t i = 0; i < per_worker[k]; ++i) Check(ev[i], at + i, w.patches);
      if (w.variant == "element") {
        double sum = 0;
        TakeGaps(ev, per_worker[k], &sum, &w.take_gaps);
        w.take_gap += sum;
      }
      ExclusiveHolds(ev, per_worker[k], [&](const TraceEvent& e, uint64_t hold, uint64_t gap) {
        held[e.code] += static_cast<double>(hold), ++w.acquisitions[e.code];
        after[e.code] += static_cast<double>(gap);
      });
    }
    if (w.take_gaps > 0) w.take_gap /= static_cast<double>(w.take_gaps);
    for (int k = 0; k < kLockClasses; ++k) {
      w.mean_hold[k] = w.acquisitions[k] > 0 ? held[k] / w.acquisitions[k] : 0;
      w.mean_after[k] = w.acquisitions[k] > 0 ? after[k] / w.acquisitions[k] : 0;
    }
    std::vector<std::vector<Piece>> pieces;
    SimOps element_line;
    uint64_t first = ~0ULL, last = 0;
    size_t at = 0;
    MutexNumbers numbers;
    for (uint64_t k : per_worker) {
      Span span;
      if (w.variant == "element") {
        span = MakeTimeline(trace.events.data() + at, k, numbers,
                            [&](const SimOp& op) { element_line.push_back(op); });
      } else {
        PieceCutter cut;
        span = MakeTimeline(trace.events.data() + at, k, numbers,
                            [&](const SimOp& op) { cut.Add(op); });
        pieces.push_back(cut.Take());
      }
      at += k;
      if (k > 0) first = std::min(first, span.first), last = std::max(last, span.last);
    }
    const uint64_t begin = h.value("begin_cycles", uint64_t{0}), end = h.value("end_cycles", uint64_t{0});
    if (first <= last && end > begin)
      w.serial_cycles = (end - begin) > (last - first) ? (end - begin) - (last - first) : 0;
    if (w.variant == "element")
      AssembleElement(w, element_line);
    else
      AssembleSections(w, pieces);
    if (w.shots.empty()) throw Bad("no shots in the trace");
    if (!queue.empty() && queue != w.queue) {
      for (SimShot& s : w.shots) {
        for (SimOps* ops : {&s.select, &s.receivers, &s.body, &s.finish, &s.advance, &s.plan})
          w.sorted_list_sections_dropped += DropSortedList(*ops);
        for (SimTransfer& t : s.transfers) w.sorted_list_sections_dropped += DropSortedList(t.body);
      }
      w.queue = queue;
    }
  } catch (const std::exception& e) {
    *why = e.what();
    return std::nullopt;
  }
  return w;
}

}  // namespace hrad
