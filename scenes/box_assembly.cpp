// Faces of boxes and rooms, cut around their contacts by a grid of the cut lines.
#include "scenes/box_assembly.h"

#include <algorithm>
#include <cmath>

namespace hrad {
namespace {

struct Rect {
  double lo[2], hi[2];
};

// The face minus the holes, as rectangles: the grid of every hole edge inside the face, each
// cell kept unless a hole covers it, runs of kept cells in a row merged.
std::vector<Rect> Subtract(const Rect& face, const std::vector<Rect>& holes) {
  std::vector<double> cuts[2];
  for (int k = 0; k < 2; ++k) {
    cuts[k] = {face.lo[k], face.hi[k]};
    for (const Rect& h : holes)
      for (double x : {h.lo[k], h.hi[k]})
        if (x > face.lo[k] && x < face.hi[k]) cuts[k].push_back(x);
    std::sort(cuts[k].begin(), cuts[k].end());
    cuts[k].erase(std::unique(cuts[k].begin(), cuts[k].end()), cuts[k].end());
  }
  std::vector<Rect> out;
  for (size_t j = 0; j + 1 < cuts[1].size(); ++j) {
    const double vm = 0.5 * (cuts[1][j] + cuts[1][j + 1]);
    size_t i = 0;
    while (i + 1 < cuts[0].size()) {
      auto covered = [&](size_t c) {
        const double um = 0.5 * (cuts[0][c] + cuts[0][c + 1]);
        for (const Rect& h : holes)
          if (um > h.lo[0] && um < h.hi[0] && vm > h.lo[1] && vm < h.hi[1]) return true;
        return false;
      };
      if (covered(i)) {
        ++i;
        continue;
      }
      size_t end = i + 1;
      while (end + 1 < cuts[0].size() && !covered(end)) ++end;
      out.push_back({{cuts[0][i], cuts[1][j]}, {cuts[0][end], cuts[1][j + 1]}});
      i = end;
    }
  }
  return out;
}

}  // namespace

void BoxAssembly::AddFace(const std::string& name, const std::string& material, int axis,
                          int sign, double plane, const Bounds3& box, bool inlay) {
  Face f;
  f.name = name;
  f.material = material;
  f.axis = axis;
  f.sign = sign;
  f.plane = plane;
  for (int k = 0; k < 2; ++k) {
    const int a = (axis + 1 + k) % 3;
    f.lo[k] = box.lo[a];
    f.hi[k] = box.hi[a];
  }
  f.inlay = inlay;
  faces_.push_back(f);
}

void BoxAssembly::Room(const Bounds3& room, const std::string& floor, const std::string& ceiling,
                       const std::string& wall) {
  AddFace("floor", floor, 2, +1, room.lo.z, room, false);
  AddFace("ceiling", ceiling, 2, -1, room.hi.z, room, false);
  AddFace("west", wall, 0, +1, room.lo.x, room, false);
  AddFace("east", wall, 0, -1, room.hi.x, room, false);
  AddFace("south", wall, 1, +1, room.lo.y, room, false);
  AddFace("north", wall, 1, -1, room.hi.y, room, false);
}

void BoxAssembly::Box(const std::string& name, const Bounds3& box, const std::string& material) {
  AddFace(name + ".west", material, 0, -1, box.lo.x, box, false);
  AddFace(name + ".east", material, 0, +1, box.hi.x, box, false);
  AddFace(name + ".south", material, 1, -1, box.lo.y, box, false);
  AddFace(name + ".north", material, 1, +1, box.hi.y, box, false);
  AddFace(name + ".bottom", material, 2, -1, box.lo.z, box, false);
  AddFace(name + ".top", material, 2, +1, box.hi.z, box, false);
}

void BoxAssembly::Inlay(const std::string& name, int axis, int sign, double plane, double u0,
                        double u1, double v0, double v1, const std::string& material) {
  Bounds3 b;
  Vec3 lo, hi;
  double* l = &lo.x;
  double* h = &hi.x;
  l[axis] = h[axis] = plane;
  l[(axis + 1) % 3] = u0;
  h[(axis + 1) % 3] = u1;
  l[(axis + 2) % 3] = v0;
  h[(axis + 2) % 3] = v1;
  b.Add(lo);
  b.Add(hi);
  AddFace(name, material, axis, sign, plane, b, true);
}

void BoxAssembly::Emit(SceneBuilder& builder, double scale) const {
  for (size_t i = 0; i < faces_.size(); ++i) {
    const Face& f = faces_[i];
    std::vector<Rect> holes;
    for (size_t j = 0; j < faces_.size(); ++j) {
      const Face& o = faces_[j];
      if (j == i || o.axis != f.axis || o.plane != f.plane) continue;
      // Face to face (opposite ways): both cut. An inlay cuts what it lies on, facing the
      // same way (not another inlay).
      const bool contact = o.sign != f.sign && !f.inlay && !o.inlay;
      const bool covered = o.sign == f.sign && o.inlay && !f.inlay;
      if (!contact && !covered) continue;
      Rect h{{std::max(f.lo[0], o.lo[0]), std::max(f.lo[1], o.lo[1])},
             {std::min(f.hi[0], o.hi[0]), std::min(f.hi[1], o.hi[1])}};
      if (h.hi[0] > h.lo[0] && h.hi[1] > h.lo[1]) holes.push_back(h);
    }
    const std::vector<Rect> pieces = Subtract({{f.lo[0], f.lo[1]}, {f.hi[0], f.hi[1]}}, holes);
    const int u = (f.axis + 1) % 3, v = (f.axis + 2) % 3;
    for (size_t k = 0; k < pieces.size(); ++k) {
      auto corner = [&](double a, double b) {
        Vec3 p;
        double* c = &p.x;
        c[f.axis] = f.plane * scale;
        c[u] = a * scale;
        c[v] = b * scale;
        return p;
      };
      const Rect& r = pieces[k];
      std::vector<Vec3> quad = {corner(r.lo[0], r.lo[1]), corner(r.hi[0], r.lo[1]),
                                corner(r.hi[0], r.hi[1]), corner(r.lo[0], r.hi[1])};
      if (f.sign < 0) std::reverse(quad.begin() + 1, quad.end());  // counter-clockwise from -axis
      const std::string name = pieces.size() == 1 && holes.empty()
                                   ? f.name
                                   : f.name + "." + std::to_string(k);
      builder.AddSurface(name, f.material, quad);
    }
  }
}

}  // namespace hrad
