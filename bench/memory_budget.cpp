// Memory limits from sysconf and the cgroup files; element costs from the solver's layout.
#include "bench/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "solver/element.h"

namespace hrad {
namespace {

// A number of bytes from a cgroup file ("max" or a missing file: none).
uint64_t CgroupLimit(const char* path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word == "max") return 0;
  try {
    return std::stoull(word);
  } catch (...) {
    return 0;
  }
}

}  // namespace

uint64_t MemoryLimitBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  uint64_t limit = pages > 0 && page > 0 ? static_cast<uint64_t>(pages) * page : 0;
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    const uint64_t cg = CgroupLimit(path);
    if (cg > 0 && (limit == 0 || cg < limit)) limit = cg;
  }
  return limit;
}

int64_t ElementsInBytes(uint64_t bytes, int order) {
  const size_t stride = ElementLayout(Shape::kParallelogram, order).stride();
  return static_cast<int64_t>(std::min<uint64_t>(bytes / (2 * stride), INT64_MAX));
}

}  // namespace hrad
