// hwloc topology probe.
#include "bench/topology.h"

#include <hwloc.h>

#include <fstream>
#include <string>

namespace hrad {
namespace {

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "unknown";
}

int64_t CacheBytes(hwloc_topology_t topo, hwloc_obj_type_t type) {
  hwloc_obj_t obj = hwloc_get_obj_by_type(topo, type, 0);
  return obj && obj->attr ? static_cast<int64_t>(obj->attr->cache.size) : 0;
}

CacheGeometry Geometry(hwloc_topology_t topo, hwloc_obj_type_t type) {
  CacheGeometry g;
  hwloc_obj_t obj = hwloc_get_obj_by_type(topo, type, 0);
  if (!obj || !obj->attr) return g;
  g.size_bytes = static_cast<int64_t>(obj->attr->cache.size);
  g.associativity = obj->attr->cache.associativity;
  g.line_bytes = static_cast<int>(obj->attr->cache.linesize);
  return g;
}

}  // namespace

HostCaches HostCacheGeometry() {
  HostCaches c;
  hwloc_topology_t topo;
  if (hwloc_topology_init(&topo) != 0) return c;
  hwloc_topology_set_icache_types_filter(topo, HWLOC_TYPE_FILTER_KEEP_ALL);
  if (hwloc_topology_load(topo) == 0) {
    c.l1i = Geometry(topo, HWLOC_OBJ_L1ICACHE);
    c.l1d = Geometry(topo, HWLOC_OBJ_L1CACHE);
    c.last_level = Geometry(topo, HWLOC_OBJ_L3CACHE);
    if (c.last_level.size_bytes == 0) c.last_level = Geometry(topo, HWLOC_OBJ_L2CACHE);
  }
  hwloc_topology_destroy(topo);
  return c;
}

nlohmann::json TopologyJson() {
  hwloc_topology_t topo;
  nlohmann::json j;
  // The whole node, the CPUs this process may not use included: under a batch scheduler's
  // cgroup (Slurm's task/cgroup) hwloc would otherwise see only the allocation, and a
  // 1-thread and an 8-thread run on one kind of node would look like two kinds.
  if (hwloc_topology_init(&topo) != 0 ||
      hwloc_topology_set_flags(topo, HWLOC_TOPOLOGY_FLAG_INCLUDE_DISALLOWED) != 0 ||
      hwloc_topology_load(topo) != 0) {
    j["available"] = false;
    return j;
  }
  const hwloc_const_cpuset_t allowed = hwloc_topology_get_allowed_cpuset(topo);
  int cores = 0;
  for (hwloc_obj_t c = nullptr; (c = hwloc_get_next_obj_by_type(topo, HWLOC_OBJ_CORE, c));)
    cores += hwloc_bitmap_intersects(c->cpuset, allowed);
  j["cores"] = cores;                       // that this process may use
  j["pus"] = hwloc_bitmap_weight(allowed);  // that this process may use
  j["node_cores"] = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_CORE);
  j["node_pus"] = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_PU);
  j["numa_nodes"] = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_NUMANODE);
  j["packages"] = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_PACKAGE);
  j["l1d_bytes"] = CacheBytes(topo, HWLOC_OBJ_L1CACHE);
  j["l2_bytes"] = CacheBytes(topo, HWLOC_OBJ_L2CACHE);
  j["l3_bytes"] = CacheBytes(topo, HWLOC_OBJ_L3CACHE);
  j["cpu"] = CpuModel();
  hwloc_topology_destroy(topo);
  return j;
}

std::string MachineClass(const nlohmann::json& topo) {
  const std::string cpu = topo.value("cpu", std::string("unknown cpu"));
  const int pus = topo.value("node_pus", topo.value("pus", 0));  // the node's, not the allocation's
  const auto kib = [](int64_t b) { return std::to_string(b / 1024) + " KiB"; };
  return cpu + ", " + std::to_string(pus) + " PUs, L1d " +
         kib(topo.value("l1d_bytes", int64_t{0})) + ", L2 " +
         kib(topo.value("l2_bytes", int64_t{0}));
}

}  // namespace hrad
