// Surfaces that lie in one plane, face the same way and overlap (a rug modelled in the plane
// of the floor, a poster in the plane of its wall) are ambiguous: neither hides the other, so
// light reaching the overlap is counted on both, and a closed scene gains energy (the
// SPLASH-2 room's rug: +0.8 % at every order). Build() repairs them as renderers treat
// decals: the smaller surface is lifted along its normal, off the plane of the larger, far
// enough for visibility to see it in front, and a warning says so.
#pragma once

#include <string>
#include <vector>

#include "scenes/scene.h"

namespace hrad {

// Coplanar: normals within 1e-6 rad of each other and every vertex of one within
// kCoplanarOverlapTolerance x the scene's diagonal of the other's plane. Overlap: the
// patches' intersection covers more than 1e-6 of the smaller's area. The smaller surface
// moves to kDecalLift x the diagonal in front of the larger's plane.
inline constexpr double kCoplanarOverlapTolerance = 1e-6;
inline constexpr double kDecalLift = 1e-5;

// Lifts every such surface (its patches and vertices); one warning per lifted surface.
// Returns the number lifted.
int LiftCoplanarOverlaps(Scene& scene, std::vector<SceneWarning>* warnings);

}  // namespace hrad
