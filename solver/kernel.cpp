// Lambert's point-to-polygon form factor with horizon clipping; polygon solid angle.
#include "solver/kernel.h"

#include <cmath>
#include <numbers>

namespace hrad {
namespace {

// atan(x) for x in [0, 1], to about 1 ulp: Cephes' rational approximation (Moshier) on
// [0, 0.66] and atan(x) = pi/4 + atan((x - 1) / (x + 1)) above. libm's atan2 was a sixth
// of every solve's time (it saves and restores the rounding mode on each call).
double AtanUnit(double x) {
  static constexpr double kP[5] = {-8.750608600031904122785e-1, -1.615753718733365076637e1,
                                   -7.500855792314704667340e1, -1.228866684490136173410e2,
                                   -6.485021904942025371773e1};
  static constexpr double kQ[5] = {2.485846490142306297962e1, 1.650270098316988542046e2,
                                   4.328810604912902668951e2, 4.853903996359136964868e2,
                                   1.945506571482613964425e2};
  static constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  double base = 0, extra = 0;
  if (x > 0.66) {
    base = std::numbers::pi / 4;
    extra = 0.5 * kMoreBits;
    x = (x - 1) / (x + 1);
  }
  const double z = x * x;
  const double p = (((kP[0] * z + kP[1]) * z + kP[2]) * z + kP[3]) * z + kP[4];
  const double q = ((((z + kQ[0]) * z + kQ[1]) * z + kQ[2]) * z + kQ[3]) * z + kQ[4];
  return base + (x + x * z * p / q + extra);
}

// The angle in [0, pi] whose sine and cosine are proportional to s >= 0 and c (not both 0).
double AngleOf(double s, double c) {
  const double ac = std::fabs(c);
  const double a = s <= ac ? AtanUnit(s / ac) : std::numbers::pi / 2 - AtanUnit(ac / s);
  return c < 0 ? std::numbers::pi - a : a;
}

}  // namespace

double PointPolygonFormFactor(const Vec3& x, const Vec3& nx, const Vec3* vertices, int n,
                              const Vec3& pn) {
  if (Dot(pn, x - vertices[0]) <= 0) return 0;  // x behind the (one-sided) emitter
  // Clip against x's tangent plane, keeping the part in front: Sutherland-Hodgman, one plane.
  Vec3 clipped[8];
  double height[4];  // of each vertex above x's tangent plane
  for (int i = 0; i < n; ++i) height[i] = Dot(nx, vertices[i] - x);
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3& a = vertices[i];
    const Vec3& b = vertices[(i + 1) % n];
    const double da = height[i], db = height[(i + 1) % n];
    if (da > 0) clipped[m++] = a;
    if ((da > 0) != (db > 0)) {
      const double t = da / (da - db);
      clipped[m++] = a + (b - a) * t;
    }
  }
  if (m < 3) return 0;
  // Each edge (a, b) seen from x subtends theta, and contributes theta (nx . a x b) / |a x b|;
  // both factors are ratios, so a and b need not be normalised.
  double sum = 0;
  Vec3 a = clipped[m - 1] - x;
  double aa = Dot(a, a);
  for (int i = 0; i < m; ++i) {
    const Vec3 b = clipped[i] - x;
    const double bb = Dot(b, b);
    const Vec3 c = Cross(a, b);
    const double cc = Dot(c, c);
    if (cc > 1e-30 * aa * bb) {  // sin(theta) > 1e-15
      const double sin_scaled = std::sqrt(cc);
      sum += AngleOf(sin_scaled, Dot(a, b)) * Dot(nx, c) / sin_scaled;
    }
    a = b;
    aa = bb;
  }
  const double f = std::fabs(sum) / (2 * std::numbers::pi);
  return std::isfinite(f) ? f : 0.0;
}

double PolygonSolidAngle(const Vec3& p, const Vec3* vertices, int n) {
  // Fan of triangles from vertex 0; each by Van Oosterom-Strackee.
  double omega = 0;
  const Vec3 r0 = vertices[0] - p;
  const double l0 = Length(r0);
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 r1 = vertices[i] - p, r2 = vertices[i + 1] - p;
    const double l1 = Length(r1), l2 = Length(r2);
    const double num = Dot(r0, Cross(r1, r2));
    const double den = l0 * l1 * l2 + Dot(r0, r1) * l2 + Dot(r0, r2) * l1 + Dot(r1, r2) * l0;
    omega += 2 * std::atan2(num, den);
  }
  return std::fabs(omega);
}

}  // namespace hrad
