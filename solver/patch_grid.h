// A uniform grid over the patches' bounding boxes, for "which patches come within distance
// d of this point" without looking at all of them.
#pragma once

#include <cstdint>
#include <vector>

#include "scenes/scene.h"

namespace hrad {

class PatchGrid {
 public:
  PatchGrid() = default;
  // About `per_cell` patches per cell on average.
  PatchGrid(const std::vector<Bounds3>& boxes, double per_cell = 8);
  // Only the patches `ids` names (indices into `boxes`); queries report those indices.
  PatchGrid(const std::vector<Bounds3>& boxes, const std::vector<int>& ids, double per_cell = 8);

  // Appends to `out` (once each) every patch whose box comes within `radius` of `p`; uses
  // `stamp` (one entry per patch, all below `epoch`) to skip repeats.
  void Query(const Vec3& p, double radius, std::vector<int>& out, std::vector<uint32_t>& stamp,
             uint32_t epoch) const {
    Query(p, radius, out, stamp, epoch, [](int) { return true; });
  }
  // The same, keeping only patches `keep` accepts (a rejected one may be offered again).
  template <typename Keep>
  void Query(const Vec3& p, double radius, std::vector<int>& out, std::vector<uint32_t>& stamp,
             uint32_t epoch, Keep&& keep) const;
  bool empty() const { return cells_.empty(); }

 private:
  int Clamp(double v, int axis) const;
  Bounds3 bounds_;
  double cell_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<uint32_t> start_;  // CSR: cell c holds slots_[start_[c] .. start_[c + 1])
  std::vector<int32_t> slots_;   // indices into boxes_ and ids_
  std::vector<Bounds3> boxes_;   // of the patches held, in slot order
  std::vector<int32_t> ids_;     // the patch each slot holds
  std::vector<int> cells_;  // non-empty marker (size of the grid)
};

template <typename Keep>
void PatchGrid::Query(const Vec3& p, double radius, std::vector<int>& out,
                      std::vector<uint32_t>& stamp, uint32_t epoch, Keep&& keep) const {
  if (cells_.empty()) return;
  const int x0 = Clamp(p.x - radius, 0), x1 = Clamp(p.x + radius, 0);
  const int y0 = Clamp(p.y - radius, 1), y1 = Clamp(p.y + radius, 1);
  const int z0 = Clamp(p.z - radius, 2), z1 = Clamp(p.z + radius, 2);
  const double r2 = radius * radius;
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const size_t c = (static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x;
        for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
          const int32_t slot = slots_[k];
          const int id = ids_[slot];
          if (stamp[id] == epoch) continue;
          const Bounds3& b = boxes_[slot];  // distance from p to the box
          double d2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double v = p[a] < b.lo[a] ? b.lo[a] - p[a] : (p[a] > b.hi[a] ? p[a] - b.hi[a] : 0);
            d2 += v * v;
          }
          if (d2 > r2 || !keep(id)) continue;
          stamp[id] = epoch;
          out.push_back(id);
        }
      }
}

}  // namespace hrad
