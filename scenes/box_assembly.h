// Closed assemblies of axis-aligned boxes in an axis-aligned room, for the hard-case scenes:
// every face is cut where it touches another face of the opposite orientation in the same
// plane (a box on the floor, two boxes side by side, a box against a wall), and where an
// inlay covers it (a lamp flush in the ceiling), so the scene stays closed and no two
// surfaces lie face to face at distance zero.
#pragma once

#include <string>
#include <vector>

#include "scenes/scene.h"

namespace hrad {

class BoxAssembly {
 public:
  // The room's six faces, facing in: `floor`, `ceiling` and `wall` materials.
  void Room(const Bounds3& room, const std::string& floor, const std::string& ceiling,
            const std::string& wall);
  // A box's six faces, facing out, named name.west, .east, .south, .north, .bottom, .top.
  void Box(const std::string& name, const Bounds3& box, const std::string& material);
  // One rectangle in the plane x[axis] = plane, facing +axis (sign > 0) or -axis, spanning
  // [u0, u1] x [v0, v1] in the next two axes (cyclic). An inlay cuts its place out of the
  // faces it lies on that face the same way.
  void Inlay(const std::string& name, int axis, int sign, double plane, double u0, double u1,
             double v0, double v1, const std::string& material);
  // Adds every face, cut into rectangles, with coordinates multiplied by `scale`.
  void Emit(SceneBuilder& builder, double scale) const;

 private:
  struct Face {
    std::string name, material;
    int axis = 0, sign = 1;
    double plane = 0, lo[2] = {0, 0}, hi[2] = {0, 0};
    bool inlay = false;
  };
  void AddFace(const std::string& name, const std::string& material, int axis, int sign,
               double plane, const Bounds3& box, bool inlay);
  std::vector<Face> faces_;
};

}  // namespace hrad
