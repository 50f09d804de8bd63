// mimalloc through dlopen, jemalloc through its prefixed static copy.
#include "variants/malloc_library.h"

#include <dlfcn.h>

#include <mutex>

namespace hrad {

// jemalloc's non-standard API under the prefix (variants/jemalloc_prefix.syms).
extern "C" {
void* hrad_je_mallocx(size_t size, int flags);
void hrad_je_dallocx(void* ptr, int flags);
int hrad_je_mallctl(const char* name, void* oldp, size_t* oldlenp, void* newp, size_t newlen);
}

namespace {

struct Mi {
  void* (*malloc)(size_t) = nullptr;
  void (*free)(void*) = nullptr;
  void (*process_info)(size_t*, size_t*, size_t*, size_t*, size_t*, size_t*, size_t*,
                       size_t*) = nullptr;
  int (*version)() = nullptr;
} mi;

int64_t MiReserved() {
  size_t elapsed, user, sys, rss, peak_rss, commit, peak_commit, faults;
  mi.process_info(&elapsed, &user, &sys, &rss, &peak_rss, &commit, &peak_commit, &faults);
  return static_cast<int64_t>(commit);  // the private instance's: element blocks only
}

void* JeAllocate(size_t bytes) { return hrad_je_mallocx(bytes, 0); }
void JeFree(void* p) { hrad_je_dallocx(p, 0); }

int64_t JeReserved() {
  uint64_t epoch = 1;
  size_t len = sizeof(epoch);
  if (hrad_je_mallctl("epoch", &epoch, &len, &epoch, len) != 0) return -1;  // refresh stats
  size_t resident = 0;
  len = sizeof(resident);
  if (hrad_je_mallctl("stats.resident", &resident, &len, nullptr, 0) != 0) return -1;
  return static_cast<int64_t>(resident);
}

}  // namespace

const MallocLibrary* Mimalloc(std::string* error) {
  static std::string failure;
  static MallocLibrary lib{"mimalloc", "", nullptr, nullptr, nullptr};
  static std::once_flag once;
  std::call_once(once, [] {
    void* h = dlopen(HRAD_MIMALLOC_LIBRARY, RTLD_NOW | RTLD_LOCAL);
    if (h == nullptr) {
      failure = std::string("cannot load ") + HRAD_MIMALLOC_LIBRARY + ": " + dlerror();
      return;
    }
    mi.malloc = reinterpret_cast<void* (*)(size_t)>(dlsym(h, "mi_malloc"));
    mi.free = reinterpret_cast<void (*)(void*)>(dlsym(h, "mi_free"));
    mi.process_info = reinterpret_cast<decltype(mi.process_info)>(dlsym(h, "mi_process_info"));
    mi.version = reinterpret_cast<int (*)()>(dlsym(h, "mi_version"));
    if (!mi.malloc || !mi.free || !mi.process_info || !mi.version) {
      failure = std::string(HRAD_MIMALLOC_LIBRARY) + " lacks mi_malloc, mi_free, mi_process_info or mi_version";
      return;
    }
    const int v = mi.version();
    lib.version = std::to_string(v / 100) + "." + std::to_string(v / 10 % 10) + "." + std::to_string(v % 10);
    lib.allocate = mi.malloc;
    lib.free = mi.free;
    lib.reserved = MiReserved;
  });
  if (lib.allocate == nullptr) {
    if (error) *error = failure;
    return nullptr;
  }
  return &lib;
}

const MallocLibrary* Jemalloc(std::string* error) {
  static const MallocLibrary lib = [] {
    MallocLibrary l{"jemalloc", "", JeAllocate, JeFree, JeReserved};
    const char* version = nullptr;
    size_t len = sizeof(version);
    if (hrad_je_mallctl("version", &version, &len, nullptr, 0) == 0 && version) l.version = version;
    return l;
  }();
  return &lib;
}

}  // namespace hrad
