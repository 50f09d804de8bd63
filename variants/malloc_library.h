// General-purpose allocators the paper's arenas are measured against (--arena mimalloc,
// --arena jemalloc), kept out of the program's own malloc, so that only element blocks come
// from them: mimalloc is loaded privately (dlopen, RTLD_LOCAL: its malloc and free replace
// nobody's); jemalloc, whose Debian shared library cannot be loaded that way (it needs
// static TLS), is linked from a copy of its static library whose public names carry the
// prefix hrad_je_ (variants/CMakeLists.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace hrad {

struct MallocLibrary {
  const char* name;
  std::string version;
  void* (*allocate)(size_t bytes);  // null when out of memory
  void (*free)(void* p);
  // Bytes the library holds from the system (mimalloc: committed; jemalloc: resident, after
  // an epoch refresh), -1 if it cannot tell. Only element blocks come from it.
  int64_t (*reserved)();
};

// The library, loaded on first use; null, with the reason in *error, if it cannot be.
const MallocLibrary* Mimalloc(std::string* error);
const MallocLibrary* Jemalloc(std::string* error);

}  // namespace hrad
