// Polygon geometry for the scene builder: Newell normal, validity checks, ear clipping.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scenes/vec3.h"

namespace hrad {

// Tolerances relative to the polygon's diameter d (its largest vertex-to-vertex distance),
// so that a scene behaves the same at any scale.
inline constexpr double kCoincidentTolerance = 1e-9;     // x d: closer vertices are one point
inline constexpr double kZeroAreaTolerance = 1e-12;      // x d^2
inline constexpr double kPlanarityTolerance = 1e-5;      // x d: distance from best-fit plane
inline constexpr double kParallelogramTolerance = 1e-6;  // x d: |v0 + v2 - v1 - v3|
// x the largest coordinate magnitude: about what a float (24 bits) or 7 significant digits
// keep of a coordinate, so that an exporter's rounding does not make a face "not planar".
inline constexpr double kCoordinatePrecision = 4e-7;

// How far from its best-fit plane a polygon's vertices may lie: the larger of
// kPlanarityTolerance x its diameter and kCoordinatePrecision x its largest |coordinate|.
double PlanarityTolerance(std::span<const Vec3> vertices, double diameter);

// Newell's normal: perpendicular to the best-fit plane, oriented by the counter-clockwise
// vertex order, of length twice the (projected) area. Robust for concave polygons.
Vec3 NewellNormal(std::span<const Vec3> vertices);

// Largest distance between two vertices.
double Diameter(std::span<const Vec3> vertices);

// Why a polygon cannot be meshed; `vertex` is the one to blame, or -1 for the whole polygon.
struct PolygonIssue {
  std::string message;
  int vertex = -1;
};

// The first reason the polygon is unfit to mesh, in this order: fewer than 3 vertices,
// a non-finite coordinate, coincident vertices, zero area, not planar, not simple.
std::optional<PolygonIssue> CheckPolygon(std::span<const Vec3> vertices);

// Four vertices with v0 + v2 = v1 + v3 within kParallelogramTolerance.
bool IsParallelogram(std::span<const Vec3> vertices);

// Splits a polygon that passed CheckPolygon into triangles by ear clipping in its plane.
// Each triangle lists vertex indices counter-clockwise about NewellNormal(vertices); a
// vertex on a straight stretch of the boundary may go unused. A triangle is returned as
// given. Empty if no valid triangulation was found (numerically hopeless input).
std::vector<std::array<int, 3>> Triangulate(std::span<const Vec3> vertices);

}  // namespace hrad
