// An independent reference for form factors with occlusion, the exact answers of the tests
// and of `hrad accuracy`: the inner integral exact (Lambert's boundary formula over the part
// of the emitter each receiver point sees, found by projecting the occluders onto the
// emitter's plane), the outer one by adaptive Gauss cubature over the receiver with an error
// estimate. Shares no code with the solver.
#pragma once

#include <vector>

#include "scenes/vec3.h"

namespace hrad {

// Howell C-11: directly opposed parallel a x b rectangles at distance c.
double FfParallel(double a, double b, double c);
// Howell C-14: from a w-wide plate to an adjoining h-high plate at 90 degrees, common edge l.
double FfPerpendicular(double l, double w, double h);

// A planar convex polygon, counter-clockwise seen from its front: normal (v1-v0) x (v2-v0).
struct ConvexPolygon {
  std::vector<Vec3> v;
  Vec3 Normal() const;  // unit
  double Area() const;
};

// Form factor from the point x (unit normal nx) to the part of `emitter` that x sees past
// `occluders` (convex, opaque from both sides; none may cross the segment's end points).
// Emitters are one-sided: zero if x is behind it.
double VisibleFormFactor(const Vec3& x, const Vec3& nx, const ConvexPolygon& emitter,
                         const std::vector<ConvexPolygon>& occluders);

struct ReferenceValue {
  double value = 0;  // F from receiver to emitter: (1 / A_r) integral over r of the above
  double error = 0;  // estimated absolute error bound of `value`
  int cells = 0;     // cubature cells used
};

// F(receiver -> emitter) past the occluders, to the absolute error `tolerance` (estimated
// from the difference of two Gauss rules on each cell). Receiver: a parallelogram (4
// vertices, v3 = v0 + v2 - v1) or a triangle.
ReferenceValue ReferenceFormFactor(const ConvexPolygon& receiver, const ConvexPolygon& emitter,
                                   const std::vector<ConvexPolygon>& occluders,
                                   double tolerance = 1e-7);

}  // namespace hrad
