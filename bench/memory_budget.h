// How much memory a solve may use: the machine's (or its cgroup's) limit, and the element
// budget that keeps a refinement inside it, so that a scene too fine for the machine stops
// refining with a reason instead of meeting the kernel's OOM killer.
#pragma once

#include <cstdint>

namespace hrad {

// The smaller of physical memory and the cgroup's memory limit (v2 memory.max, v1
// memory.limit_in_bytes), in bytes; 0 if neither can be read.
uint64_t MemoryLimitBytes();

// The share of MemoryLimitBytes() the element arenas may take by default.
inline constexpr double kDefaultMemoryShare = 0.5;

// Elements of the given order that fit in `bytes`: each costs its layout's stride (the
// parallelogram's, the larger) twice over (children come four at a time in arena blocks, and
// the parallel variants keep emitter copies beside the mesh).
int64_t ElementsInBytes(uint64_t bytes, int order);

}  // namespace hrad
