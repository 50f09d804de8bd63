// Composition, powers and exact quarter-turn rotations of MGF transforms.
#include "scenes/mgf_transform.h"

#include <cmath>

namespace hrad::mgf {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

Affine Then(const Affine& first, const Affine& second) {
  Affine r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.m[i][j] = second.m[i][0] * first.m[0][j] + second.m[i][1] * first.m[1][j] +
                  second.m[i][2] * first.m[2][j];
    }
  }
  r.t = second(first.t);
  return r;
}

Affine Power(Affine a, long n) {
  Affine r;
  for (; n > 0; n >>= 1, a = Then(a, a)) {
    if (n & 1) r = Then(r, a);
  }
  return r;
}

Affine Rotation(int axis, double degrees) {
  double c = std::cos(degrees * kPi / 180), s = std::sin(degrees * kPi / 180);
  const double quarters = degrees / 90;
  if (quarters == std::round(quarters) && std::fabs(quarters) < 1e9) {
    const int q = ((static_cast<long>(quarters) % 4) + 4) % 4;
    c = (q == 0) - (q == 2);
    s = (q == 1) - (q == 3);
  }
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  Affine r;
  r.m[i][i] = c;
  r.m[i][j] = -s;
  r.m[j][i] = s;
  r.m[j][j] = c;
  return r;
}

}  // namespace hrad::mgf
