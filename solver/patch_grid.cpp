// Uniform grid of patch boxes.
#include "solver/patch_grid.h"

#include <algorithm>
#include <cmath>

namespace hrad {

namespace {
std::vector<int> AllOf(size_t n) {
  std::vector<int> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = static_cast<int>(i);
  return ids;
}
}  // namespace

PatchGrid::PatchGrid(const std::vector<Bounds3>& all, double per_cell)
    : PatchGrid(all, AllOf(all.size()), per_cell) {}

PatchGrid::PatchGrid(const std::vector<Bounds3>& all, const std::vector<int>& ids, double per_cell)
    : ids_(ids.begin(), ids.end()) {
  boxes_.reserve(ids.size());
  for (int id : ids) boxes_.push_back(all[id]);
  const std::vector<Bounds3>& boxes = boxes_;
  for (const Bounds3& b : boxes) bounds_.Add(b);
  if (boxes.empty() || bounds_.Empty()) return;
  const Vec3 ext = bounds_.Extent();
  const double volume = std::max(ext.x, 1e-9 * bounds_.Diagonal()) *
                        std::max(ext.y, 1e-9 * bounds_.Diagonal()) *
                        std::max(ext.z, 1e-9 * bounds_.Diagonal());
  const double cells_wanted = std::max(1.0, boxes.size() / per_cell);
  cell_ = std::cbrt(volume / cells_wanted);
  for (int a = 0; a < 3; ++a)
    dims_[a] = std::clamp(static_cast<int>(std::ceil(ext[a] / cell_)), 1, 1024);
  const size_t n = static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2];
  std::vector<uint32_t> count(n + 1, 0);
  auto each_cell = [&](const Bounds3& b, auto&& f) {
    const int x0 = Clamp(b.lo.x, 0), x1 = Clamp(b.hi.x, 0);
    const int y0 = Clamp(b.lo.y, 1), y1 = Clamp(b.hi.y, 1);
    const int z0 = Clamp(b.lo.z, 2), z1 = Clamp(b.hi.z, 2);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) f((static_cast<size_t>(z) * dims_[1] + y) * dims_[0] + x);
  };
  for (const Bounds3& b : boxes) each_cell(b, [&](size_t c) { ++count[c + 1]; });
  start_.assign(n + 1, 0);
  for (size_t c = 0; c < n; ++c) start_[c + 1] = start_[c] + count[c + 1];
  slots_.resize(start_[n]);
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < boxes.size(); ++i)
    each_cell(boxes[i], [&](size_t c) { slots_[fill[c]++] = static_cast<int32_t>(i); });
  cells_.assign(1, 1);
}

int PatchGrid::Clamp(double v, int axis) const {
  const int i = static_cast<int>(std::floor((v - bounds_.lo[axis]) / cell_));
  return std::clamp(i, 0, dims_[axis] - 1);
}

}  // namespace hrad
