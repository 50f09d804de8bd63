// The task trace of one run (`hrad solve … --trace FILE`): every phase interval, lock
// request, idle wait, transfer and shot of every worker, on the invariant TSC, recorded into
// the worker's own buffer (no lock, no system call on the hot path) and written once after
// the run. What `hrad simulate` replays; the file format is bench/trace_file.h's.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace hrad {

enum class TraceKind : uint8_t {
  kPhase = 1,     // [start, end) in phase `code` (a Phase); the waits inside it included.
                  // Not recorded: transfer (the transfer events cover it) and scheduling
                  // (what is left of the worker's clock)
  kLock = 2,      // requested at start, acquired at mid, released at end; `code` its
                  // LockClass, `a` the mutex (numbered in the order first traced);
                  // `reserved` 1 when taken by a try_lock
  kIdle = 3,      // waiting for a task, [start, end)
  kTransfer = 4,  // emitter patch `a` into receiver patch `b`, [start, end); `code` 0 a
                  // whole transfer, 1 a split transfer's top, 2 one of its element pairs
  kShot = 5,      // emitter `a` selected (`code` 0, BeginEmitter) or finished (`code` 1,
                  // FinishEmitter) at start = end; between them its transfers may run on
                  // any worker. The sequential solver's shots are its transfers' emitters.
  kLure = 6,      // a lure made at start = end for receiver `b` from emitter `a`
  kBarrier = 7,   // waiting at the final barrier, [start, end)
};

// 40 bytes; in the file as they are here (little-endian x86-64). Made by MakeTraceEvent.
struct TraceEvent {
  uint64_t start, mid, end;
  uint32_t a, b;
  TraceKind kind;
  uint8_t code;
  uint16_t worker;
  uint32_t reserved;
};
static_assert(sizeof(TraceEvent) == 40);
static_assert(std::is_trivially_default_constructible_v<TraceEvent>);

inline TraceEvent MakeTraceEvent(TraceKind kind, uint8_t code, uint64_t start, uint64_t mid,
                                 uint64_t end, uint32_t a = 0, uint32_t b = 0) {
  TraceEvent e;
  e.start = start, e.mid = mid, e.end = end, e.a = a, e.b = b;
  e.kind = kind, e.code = code, e.worker = 0, e.reserved = 0;
  return e;
}

// An event as a worker's buffer holds it: 24 bytes, not the file's 40 (a TraceEvent less its
// worker, which is the buffer's, with its kind, code and flag in the top bits of its start
// and mid and end as offsets from start). Fewer bytes to store and for the kernel to zero on
// first touch: that zeroing was 6.7 % of a traced 2-thread run's samples at 40 bytes.
// An event that does not fit (an offset of 2^32 - 1 cycles or more, 1.4 s at 3 GHz; a start
// past 2^56 cycles; a code past 7) is `extended`: whole, in the two records after this one.
// Trivial (no member initialisers): chunks are not zeroed before use.
struct RecordedEvent {
  uint64_t head;  // start (bits 0-55), kind (56-58), code (59-61), try_lock (62), extended (63)
  uint32_t end_offset, mid_offset;  // end - start, mid - start
  uint32_t a, b;

  static constexpr int kStartBits = 56;
  static constexpr uint64_t kStartMask = (uint64_t{1} << kStartBits) - 1;
  static constexpr uint64_t kExtended = uint64_t{1} << 63;
  // Records an event takes: 1, or 3 when extended. A one-record head is never 0 (kind 0 is
  // extended), which marks a chunk's unused end.
  static int Records(const TraceEvent& e) {
    const auto kind = static_cast<uint8_t>(e.kind);
    return e.start <= kStartMask && e.end - e.start < (uint64_t{1} << 32) &&
                   e.mid - e.start < (uint64_t{1} << 32) && e.code < 8 && kind > 0 &&
                   kind < 8 && e.reserved < 2
               ? 1
               : 3;
  }
};
static_assert(sizeof(RecordedEvent) == 24);
static_assert(2 * sizeof(RecordedEvent) >= sizeof(TraceEvent));
static_assert(std::is_trivially_default_constructible_v<RecordedEvent>);

// One worker's events, in chunks (appending never moves what is recorded: no pause to copy).
class TraceBuffer {
 public:
  explicit TraceBuffer(uint16_t worker) : worker_(worker) {}
  void Add(const TraceEvent& e) {
    const int n = RecordedEvent::Records(e);
    if (!Room(n)) {
      ++dropped_;  // past the recorder's memory limit: counted, not kept
      return;
    }
    RecordedEvent* r = chunks_.back().get() + used_;
    if (n == 1) {
      r->head = e.start | uint64_t{static_cast<uint8_t>(e.kind)} << 56 |
                uint64_t{e.code} << 59 | uint64_t{e.reserved} << 62;
      r->end_offset = static_cast<uint32_t>(e.end - e.start);
      r->mid_offset = static_cast<uint32_t>(e.mid - e.start);
      r->a = e.a, r->b = e.b;
    } else {
      r->head = RecordedEvent::kExtended;
      std::memcpy(static_cast<void*>(r + 1), &e, sizeof e);
    }
    used_ += n;
    ++events_;
  }
  uint64_t dropped() const { return dropped_; }
  size_t size() const { return events_; }  // events (an extended one's three records are one)
  uint16_t worker() const { return worker_; }
  // Calls f(const TraceEvent&) for every event in the order recorded, worker set.
  template <typename F>
  void ForEach(F&& f) const {
    for (size_t c = 0; c < chunks_.size(); ++c) {
      const RecordedEvent* r = chunks_[c].get();
      const size_t n = c + 1 == chunks_.size() ? used_ : kChunk;
      for (size_t i = 0; i < n; ++i) {
        if (r[i].head == 0) continue;  // a chunk's unused end (Records)
        TraceEvent e;
        if (r[i].head & RecordedEvent::kExtended) {
          std::memcpy(&e, static_cast<const void*>(r + i + 1), sizeof e);  // Room kept it here
          i += 2;
        } else {
          const uint64_t h = r[i].head;
          e.start = h & RecordedEvent::kStartMask;
          e.mid = e.start + r[i].mid_offset, e.end = e.start + r[i].end_offset;
          e.a = r[i].a, e.b = r[i].b;
          e.kind = static_cast<TraceKind>(h >> 56 & 7), e.code = static_cast<uint8_t>(h >> 59 & 7);
          e.reserved = static_cast<uint32_t>(h >> 62 & 1);
        }
        e.worker = worker_;
        f(e);
      }
    }
  }

 private:
  // 8 MiB chunks on transparent huge pages where the kernel offers them: a first write
  // faults once per 2 MiB instead of once per 4 KiB (a 2-thread office-floor trace is
  // 1.3 GB: 310,000 small-page faults).
  static constexpr size_t kChunkBytes = 8u << 20;
  static constexpr size_t kChunk = kChunkBytes / sizeof(RecordedEvent);
  struct Free {
    void operator()(RecordedEvent* p) const;
  };
  // Room for `records` more in the last chunk (a new one if need be, the old one's last
  // records marked unused); false past the limit.
  bool Room(size_t records) {
    if (!chunks_.empty() && used_ + records <= kChunk) return true;
    if (!chunks_.empty())
      for (size_t i = used_; i < kChunk; ++i) chunks_.back().get()[i].head = 0;
    if (full_ || !NewChunk()) {
      full_ = true;
      return false;
    }
    return true;
  }
  bool NewChunk();  // false past the recorder's memory limit
  uint16_t worker_;
  size_t used_ = 0;
  size_t events_ = 0;
  bool full_ = false;
  uint64_t dropped_ = 0;
  std::vector<std::unique_ptr<RecordedEvent, Free>> chunks_;
};

// The process's recorder: off unless a run asked for a trace. While on, every worker that
// takes a counter slot (SetCurrentWorkerCounters) gets a buffer of its own.
namespace trace {
// Recording on, the buffers together allowed `max_bytes` (past it, events are counted as
// dropped, not kept: a trace never takes the memory the solve needs).
void Start(uint64_t max_bytes);
bool Active();
// A new buffer for worker `worker` (its slot's index in the run); null when off.
TraceBuffer* NewBuffer(int worker);
// Stops recording and hands over every buffer, by worker.
std::vector<std::unique_ptr<TraceBuffer>> Stop();
// A number for a traced mutex, 1, 2, … in the order first seen.
uint32_t NextObject();
}  // namespace trace

}  // namespace hrad
