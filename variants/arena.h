// Element allocators for the parallel variants (the paper's section 4.4): per-thread arenas
// whose blocks carry their arena so any thread can free them; one global heap behind one
// instrumented lock (the paper's bottleneck); the C library's allocator; and two modern
// general-purpose ones, mimalloc and jemalloc, private to the element blocks.
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include <string>

#include "solver/allocator.h"
#include "solver/sync.h"
#include "variants/malloc_library.h"
#include "variants/variant.h"

namespace hrad {

// Owner worker (the thread whose counter slot allocated first, or the thread itself outside
// a measured run; oneTBB may run one slot on several threads in turn): a single-threaded
// arena, no lock. A block freed by another thread goes onto
// the arena's lock-free remote list, which the owner takes back on its next allocation.
class ThreadArena final : public ElementAllocator {
 public:
  explicit ThreadArena(size_t chunk_bytes = size_t{2} << 20) : heap_(chunk_bytes) {}
  void* Allocate(size_t bytes) override;
  MemoryStats Stats() const override;

 protected:
  void Free(void* p, size_t bytes) override;

 private:
  void DrainRemote();

  ArenaAllocator heap_;                   // the owner's
  std::atomic<void*> remote_{nullptr};    // blocks freed by other threads (raw, linked)
  std::atomic<int64_t> remote_bytes_{0};  // their payload bytes, not yet drained
  std::atomic<int64_t> remote_frees_{0};
  const void* owner_thread_ = nullptr;  // set on first allocation
};

// One heap for all threads behind one lock of class `allocator`.
class GlobalHeap final : public ElementAllocator {
 public:
  void* Allocate(size_t bytes) override;
  MemoryStats Stats() const override;

 protected:
  void Free(void* p, size_t bytes) override;

 private:
  mutable InstrumentedMutex mutex_{LockClass::kAllocator};
  ArenaAllocator heap_;
};

// malloc / free. Reserved is what malloc reports it holds for the process (mallinfo2).
class SystemAllocator final : public ElementAllocator {
 public:
  void* Allocate(size_t bytes) override;
  MemoryStats Stats() const override;

 protected:
  void Free(void* p, size_t bytes) override;

 private:
  std::atomic<int64_t> in_use_{0}, allocations_{0}, frees_{0};
};

// mimalloc or jemalloc, thread-safe by themselves (per-thread heaps / caches). Reserved is
// what the library says it holds from the system, unknown if it cannot tell.
class LibraryHeap final : public ElementAllocator {
 public:
  explicit LibraryHeap(const MallocLibrary& library) : library_(library) {}
  void* Allocate(size_t bytes) override;
  MemoryStats Stats() const override;

 protected:
  void Free(void* p, size_t bytes) override;

 private:
  const MallocLibrary& library_;
  std::atomic<int64_t> in_use_{0}, allocations_{0}, frees_{0};
};

// Why an arena kind cannot be used here (a library that does not load), or "".
std::string ArenaUnavailable(ArenaKind kind);

// The allocators of a run: one per worker (thread arenas) or one shared by all.
struct Arenas {
  std::vector<std::unique_ptr<ElementAllocator>> owned;
  std::vector<ElementAllocator*> per_worker;

  static Arenas Make(ArenaKind kind, int workers);
  MemoryStats Stats() const;
};

}  // namespace hrad
