// Where element blocks come from: the seam the variants' arenas plug into. Every block
// carries a small header naming the allocator that made it, so any thread can hand any
// block back (ElementAllocator::Release) and it returns to its owner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hrad {

struct MemoryStats {
  int64_t bytes_in_use = 0;    // handed out and not freed (block payloads)
  int64_t bytes_reserved = 0;  // obtained from the system for blocks
  int64_t allocations = 0;
  int64_t frees = 0;
  bool reserved_known = true;  // false where an allocator cannot tell what it reserved

  MemoryStats& operator+=(const MemoryStats& o) {
    bytes_in_use += o.bytes_in_use;
    bytes_reserved += o.bytes_reserved;
    allocations += o.allocations;
    frees += o.frees;
    reserved_known = reserved_known && o.reserved_known;
    return *this;
  }
};

// Allocates element storage, 8-byte aligned. Called once per subdivision (a block of 4
// children), never per element pair, so a virtual call is cheap next to the work it enables.
class ElementAllocator {
 public:
  static constexpr size_t kHeaderBytes = 16;

  virtual ~ElementAllocator() = default;
  virtual void* Allocate(size_t bytes) = 0;
  virtual MemoryStats Stats() const = 0;

  // Returns a block to the allocator that made it, from any thread.
  static void Release(void* p, size_t bytes) {
    if (p == nullptr) return;
    OwnerOf(p)->Free(p, bytes);
  }

 protected:
  // Frees a block this allocator made; may be called from another thread than the owner's
  // (implementations that are not thread-safe document that they are single-threaded).
  virtual void Free(void* p, size_t bytes) = 0;

  struct BlockHeader {
    ElementAllocator* owner;
    uint64_t bytes;
  };
  static_assert(sizeof(BlockHeader) == kHeaderBytes);
  // Writes the header at raw and returns the payload after it.
  void* Stamp(void* raw, size_t bytes) {
    auto* h = static_cast<BlockHeader*>(raw);
    h->owner = this;
    h->bytes = bytes;
    return static_cast<char*>(raw) + kHeaderBytes;
  }
  static void* RawOf(void* p) { return static_cast<char*>(p) - kHeaderBytes; }
  // Takes a block `inner` made for this allocator: restamps it so that it comes back here.
  void* Adopt(void* inner, size_t bytes) { return Stamp(RawOf(inner), bytes); }
  // Hands a block this allocator adopted back to `inner`, which made it.
  static void ReturnTo(ElementAllocator* inner, void* p, size_t bytes) {
    static_cast<BlockHeader*>(RawOf(p))->owner = inner;
    inner->Free(p, bytes);
  }
  static ElementAllocator* OwnerOf(void* p) { return static_cast<BlockHeader*>(RawOf(p))->owner; }
};

// A single-threaded chunked arena with per-size free lists: no per-element heap calls.
class ArenaAllocator final : public ElementAllocator {
 public:
  explicit ArenaAllocator(size_t chunk_bytes = size_t{4} << 20);
  ~ArenaAllocator() override;
  ArenaAllocator(const ArenaAllocator&) = delete;
  ArenaAllocator& operator=(const ArenaAllocator&) = delete;

  void* Allocate(size_t bytes) override;
  MemoryStats Stats() const override { return stats_; }

 protected:
  void Free(void* p, size_t bytes) override;

 private:
  struct FreeList {
    size_t bytes;
    void* head;
  };
  size_t chunk_bytes_;
  std::vector<void*> chunks_;
  char* cursor_ = nullptr;
  size_t left_ = 0;
  std::vector<FreeList> free_lists_;  // few distinct sizes: linear search is fine
  MemoryStats stats_;
};

}  // namespace hrad
