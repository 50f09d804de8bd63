// The process's trace recorder: see trace.h.
#include "solver/trace.h"

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <mutex>
#include <new>

namespace hrad {

void TraceBuffer::Free::operator()(RecordedEvent* p) const { std::free(p); }

namespace trace {
namespace {
std::atomic<uint64_t> g_bytes{0}, g_limit{0};
}  // namespace
}  // namespace trace

bool TraceBuffer::NewChunk() {
  if (trace::g_bytes.fetch_add(kChunkBytes) + kChunkBytes > trace::g_limit.load()) return false;
  void* p = std::aligned_alloc(2u << 20, kChunkBytes);
  if (p == nullptr) return false;
  madvise(p, kChunkBytes, MADV_HUGEPAGE);  // advice: ignored where THP is off
  chunks_.emplace_back(static_cast<RecordedEvent*>(p));
  used_ = 0;
  return true;
}

}  // namespace hrad

namespace hrad::trace {
namespace {

std::atomic<bool> g_active{false};
std::atomic<uint32_t> g_objects{0};
std::mutex g_mutex;  // registration only: once per worker, never on the hot path
std::vector<std::unique_ptr<TraceBuffer>> g_buffers;

}  // namespace

void Start(uint64_t max_bytes) {
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_buffers.clear();
  g_objects.store(0);
  g_bytes.store(0);
  g_limit.store(max_bytes);
  g_active.store(true);
}

bool Active() { return g_active.load(std::memory_order_relaxed); }

TraceBuffer* NewBuffer(int worker) {
  if (!Active()) return nullptr;
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_buffers.push_back(std::make_unique<TraceBuffer>(static_cast<uint16_t>(worker)));
  return g_buffers.back().get();
}

std::vector<std::unique_ptr<TraceBuffer>> Stop() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_active.store(false);
  std::vector<std::unique_ptr<TraceBuffer>> out = std::move(g_buffers);
  g_buffers.clear();
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a->worker() < b->worker(); });
  return out;
}

uint32_t NextObject() { return g_objects.fetch_add(1, std::memory_order_relaxed) + 1; }

}  // namespace hrad::trace
