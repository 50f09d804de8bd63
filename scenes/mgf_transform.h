// MGF's transforms (xf): affine maps, composed, repeated and rotated as mgflib does.
#pragma once

#include <array>

#include "scenes/vec3.h"

namespace hrad::mgf {

// p -> m p + t.
struct Affine {
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  Vec3 t{0, 0, 0};

  Vec3 Linear(const Vec3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z,
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z,
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z};
  }
  Vec3 operator()(const Vec3& p) const { return Linear(p) + t; }
  double Det() const {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
};

// `first`, then `second`.
Affine Then(const Affine& first, const Affine& second);

// `a` applied n times.
Affine Power(Affine a, long n);

// Counter-clockwise about `axis` (0, 1, 2: x, y, z) seen from its tip; exact for multiples
// of 90 degrees, so that rotated boxes stay axis-aligned.
Affine Rotation(int axis, double degrees);

}  // namespace hrad::mgf
