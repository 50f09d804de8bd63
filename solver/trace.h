// The task trace of one run (`hrad solve … --trace FILE`): every phase interval, lock
// request, idle wait, transfer and shot of every worker, on the invariant TSC, recorded into
// the worker's own buffer (no lock, no system call on the hot path) and written once after
// the run. What `hrad simulate` replays; the file format is bench/trace_file.h's.
#pragma once

#include <cstdint>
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

// 40 bytes; in the file as they are in memory (little-endian x86-64).
// Trivial (no member initialisers): a buffer's chunks are not zeroed before use. Made by
// MakeTraceEvent.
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

// One worker's events, in chunks (appending never moves what is recorded: no pause to copy).
class TraceBuffer {
 public:
  explicit TraceBuffer(uint16_t worker) : worker_(worker) {}
  void Add(TraceEvent e) {
    if (used_ == kChunk || chunks_.empty()) {
      if (full_ || !NewChunk()) {
        full_ = true;  // past the recorder's memory limit: counted, not kept
        ++dropped_;
        return;
      }
    }
    e.worker = worker_;
    chunks_.back().get()[used_++] = e;
  }
  uint64_t dropped() const { return dropped_; }
  size_t size() const { return chunks_.empty() ? 0 : (chunks_.size() - 1) * kChunk + used_; }
  const TraceEvent& operator[](size_t i) const { return chunks_[i / kChunk].get()[i % kChunk]; }
  // The events as recorded, in contiguous runs (what a writer streams without a copy).
  size_t chunk_count() const { return chunks_.size(); }
  std::span<const TraceEvent> chunk(size_t c) const {
    return {chunks_[c].get(), c + 1 == chunks_.size() ? used_ : kChunk};
  }
  uint16_t worker() const { return worker_; }

 private:
  // 8 MiB chunks on transparent huge pages where the kernel offers them: a first write
  // faults once per 2 MiB instead of once per 4 KiB (a 2-thread office-floor trace is
  // 1.3 GB: 310,000 small-page faults).
  static constexpr size_t kChunkBytes = 8u << 20;
  static constexpr size_t kChunk = kChunkBytes / sizeof(TraceEvent);
  struct Free {
    void operator()(TraceEvent* p) const;
  };
  bool NewChunk();  // false past the recorder's memory limit
  uint16_t worker_;
  size_t used_ = 0;
  bool full_ = false;
  uint64_t dropped_ = 0;
  std::vector<std::unique_ptr<TraceEvent, Free>> chunks_;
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
