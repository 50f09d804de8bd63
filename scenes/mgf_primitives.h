// MGF's curved primitives and prisms, cut into polygons before any transform applies.
#pragma once

#include <vector>

#include "scenes/vec3.h"

namespace hrad {

// How finely curved MGF primitives are cut into polygons: every circle (cyl, cone, ring, and
// each band of a sphere or a torus) into kMgfCircleSegments pieces, a sphere into
// kMgfSphereBands bands of latitude, a torus's tube into kMgfTubeSegments. A sphere gives
// segments x bands surfaces, a cylinder, cone or ring segments, a torus segments x tube.
inline constexpr int kMgfCircleSegments = 16;
inline constexpr int kMgfSphereBands = 8;
inline constexpr int kMgfTubeSegments = 8;

using Polygons = std::vector<std::vector<Vec3>>;

// Bands of latitude about the z axis: quadrilaterals, and triangles at the poles. A negative
// radius turns the normals inward. radius != 0.
Polygons MgfSphere(const Vec3& centre, double radius);

// An open-ended truncated cone between circles about p1 and p2, normals outward for
// positive radii and inward for negative ones (one radius may be zero: an apex). The radii
// are not both zero and share a sign; p1 != p2.
Polygons MgfCone(const Vec3& p1, double r1, const Vec3& p2, double r2);

// A disc (rmin 0) or annulus about `centre`, facing along `normal` (non-zero).
// 0 <= rmin < rmax.
Polygons MgfRing(const Vec3& centre, const Vec3& normal, double rmin, double rmax);

// A torus about `centre` and its axis `normal` (non-zero), between the radii |rmin| and
// |rmax| from the axis; normals outward, inward when the radii are negative. The radii share
// a sign (rmin may be 0) and |rmin| < |rmax|.
Polygons MgfTorus(const Vec3& centre, const Vec3& normal, double rmin, double rmax);

// The base polygon, a copy moved `length` against its normal (`normal`, unit), and the sides
// between: a closed solid facing out (in, for a negative length).
Polygons MgfPrism(const std::vector<Vec3>& base, const Vec3& normal, double length);

}  // namespace hrad
