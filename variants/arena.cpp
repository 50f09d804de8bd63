// Thread arenas, the global heap and the system allocator.
#include "variants/arena.h"

#include <malloc.h>

#include <cstdlib>
#include <new>
#include <stdexcept>
#include <thread>

namespace hrad {
namespace {

// The worker calling: its counter slot if it has one (a oneTBB slot may pass between
// threads, never run on two at once), else the thread.
const void* ThisThread() {
  if (const WorkerCounters* slot = CurrentWorkerCounters()) return slot;
  static thread_local char marker;
  return &marker;
}

// ThreadSanitizer does not see the libraries' own synchronisation: a block's reuse by
// another thread follows its free.
#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
void ReusedAfterFree(void* raw) { __tsan_acquire(raw); }
void FreedForReuse(void* raw) { __tsan_release(raw); }
#else
void ReusedAfterFree(void*) {}
void FreedForReuse(void*) {}
#endif

const MallocLibrary* LibraryOf(ArenaKind kind, std::string* error) {
  if (kind == ArenaKind::kMimalloc) return Mimalloc(error);
  if (kind == ArenaKind::kJemalloc) return Jemalloc(error);
  return nullptr;
}

}  // namespace

void ThreadArena::DrainRemote() {
  void* raw = remote_.exchange(nullptr, std::memory_order_acquire);
  while (raw != nullptr) {
    void* next = *static_cast<void**>(raw);  // the link overwrote the owner, not the size
    const size_t bytes = static_cast<BlockHeader*>(raw)->bytes;
    void* p = static_cast<char*>(raw) + kHeaderBytes;
    remote_bytes_.fetch_sub(static_cast<int64_t>(bytes), std::memory_order_relaxed);
    remote_frees_.fetch_sub(1, std::memory_order_relaxed);
    ReturnTo(&heap_, p, bytes);
    raw = next;
  }
}

void* ThreadArena::Allocate(size_t bytes) {
  if (owner_thread_ == nullptr) owner_thread_ = ThisThread();
  if (remote_.load(std::memory_order_relaxed) != nullptr) DrainRemote();
  return Adopt(heap_.Allocate(bytes), bytes);
}

void ThreadArena::Free(void* p, size_t bytes) {
  if (owner_thread_ == ThisThread() || owner_thread_ == nullptr) return ReturnTo(&heap_, p, bytes);
  // Another thread's block: onto the owner's remote list (only pushes and take-all, so no
  // ABA problem).
  void* raw = RawOf(p);
  remote_bytes_.fetch_add(static_cast<int64_t>(bytes), std::memory_order_relaxed);
  remote_frees_.fetch_add(1, std::memory_order_relaxed);
  void* head = remote_.load(std::memory_order_relaxed);
  do {
    *static_cast<void**>(raw) = head;
  } while (!remote_.compare_exchange_weak(head, raw, std::memory_order_release,
                                          std::memory_order_relaxed));
}

MemoryStats ThreadArena::Stats() const {
  MemoryStats s = heap_.Stats();
  s.bytes_in_use -= remote_bytes_.load(std::memory_order_relaxed);
  s.frees += remote_frees_.load(std::memory_order_relaxed);
  return s;
}

// The global heap forwards to a single-threaded arena under its lock.
void* GlobalHeap::Allocate(size_t bytes) {
  std::lock_guard<InstrumentedMutex> lock(mutex_);
  return Adopt(heap_.Allocate(bytes), bytes);  // so that frees come back through this lock
}

void GlobalHeap::Free(void* p, size_t bytes) {
  std::lock_guard<InstrumentedMutex> lock(mutex_);
  ReturnTo(&heap_, p, bytes);
}

MemoryStats GlobalHeap::Stats() const {
  std::lock_guard<InstrumentedMutex> lock(mutex_);
  return heap_.Stats();
}

void* SystemAllocator::Allocate(size_t bytes) {
  void* raw = std::malloc(bytes + kHeaderBytes);
  if (raw == nullptr) throw std::bad_alloc();
  in_use_.fetch_add(static_cast<int64_t>(bytes), std::memory_order_relaxed);
  allocations_.fetch_add(1, std::memory_order_relaxed);
  return Stamp(raw, bytes);
}

void SystemAllocator::Free(void* p, size_t bytes) {
  in_use_.fetch_sub(static_cast<int64_t>(bytes), std::memory_order_relaxed);
  frees_.fetch_add(1, std::memory_order_relaxed);
  std::free(RawOf(p));
}

MemoryStats SystemAllocator::Stats() const {
  MemoryStats s;
  s.bytes_in_use = in_use_.load();
  s.allocations = allocations_.load();
  s.frees = frees_.load();
  const struct mallinfo2 mi = mallinfo2();
  s.bytes_reserved = static_cast<int64_t>(mi.arena + mi.hblkhd);  // the whole process's heap
  return s;
}

void* LibraryHeap::Allocate(size_t bytes) {
  void* raw = library_.allocate(bytes + kHeaderBytes);
  if (raw == nullptr) throw std::bad_alloc();
  ReusedAfterFree(raw);
  in_use_.fetch_add(static_cast<int64_t>(bytes), std::memory_order_relaxed);
  allocations_.fetch_add(1, std::memory_order_relaxed);
  return Stamp(raw, bytes);
}

void LibraryHeap::Free(void* p, size_t bytes) {
  in_use_.fetch_sub(static_cast<int64_t>(bytes), std::memory_order_relaxed);
  frees_.fetch_add(1, std::memory_order_relaxed);
  void* raw = RawOf(p);
  FreedForReuse(raw);
  library_.free(raw);
}

MemoryStats LibraryHeap::Stats() const {
  MemoryStats s;
  s.bytes_in_use = in_use_.load();
  s.allocations = allocations_.load();
  s.frees = frees_.load();
  const int64_t reserved = library_.reserved();
  if (reserved >= 0) s.bytes_reserved = reserved;
  else s.reserved_known = false;
  return s;
}

std::string ArenaUnavailable(ArenaKind kind) {
  std::string error;
  if (kind == ArenaKind::kMimalloc || kind == ArenaKind::kJemalloc)
    if (LibraryOf(kind, &error) == nullptr) return error;
  return "";
}

Arenas Arenas::Make(ArenaKind kind, int workers) {
  Arenas a;
  if (kind == ArenaKind::kThread) {
    for (int i = 0; i < workers; ++i) {
      a.owned.push_back(std::make_unique<ThreadArena>());
      a.per_worker.push_back(a.owned.back().get());
    }
    return a;
  }
  std::string error;
  if (kind == ArenaKind::kGlobal) {
    a.owned.push_back(std::make_unique<GlobalHeap>());
  } else if (kind == ArenaKind::kSystem) {
    a.owned.push_back(std::make_unique<SystemAllocator>());
  } else {
    const MallocLibrary* library = LibraryOf(kind, &error);
    if (library == nullptr) throw std::invalid_argument("--arena " + std::string(ArenaName(kind)) + ": " + error);
    a.owned.push_back(std::make_unique<LibraryHeap>(*library));
  }
  a.per_worker.assign(workers, a.owned.back().get());
  return a;
}

MemoryStats Arenas::Stats() const {
  MemoryStats total;
  for (const auto& a : owned) total += a->Stats();
  return total;
}

}  // namespace hrad
