// The machine a result was measured on, from hwloc.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

namespace hrad {

// {"cores", "pus", "numa_nodes", "packages", "l1d_bytes", "l2_bytes", "l3_bytes", "cpu"}
nlohmann::json TopologyJson();
// A machine's class from its TopologyJson: "CPU model, N PUs, L1d X KiB, L2 Y KiB". Runs of
// one class compare; runs of different classes are never pooled.
std::string MachineClass(const nlohmann::json& topology);

// One cache's geometry; size 0 when hwloc does not know it.
struct CacheGeometry {
  int64_t size_bytes = 0;
  int associativity = 0;  // ways; 0 unknown, -1 fully associative
  int line_bytes = 0;
};

// What cachegrind simulates: L1 instruction, L1 data and the last level (L3, else L2).
struct HostCaches {
  CacheGeometry l1i, l1d, last_level;
};
HostCaches HostCacheGeometry();

}  // namespace hrad
