// Faces from files hrad did not write (MGF, OBJ): what the loaders make of a face that is
// legal in its format, or slightly wrong in the ways real exporters are, before the scene
// builder sees it. Holes (MGF seams and fh contours), faces out of plane, crossing
// themselves, or with repeated and collinear vertices become triangles the builder accepts;
// a face with no area is dropped. What was changed is said, so the loader can warn.
#pragma once

#include <array>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "scenes/polygon.h"
#include "scenes/vec3.h"

namespace hrad {

// How a face was changed (kind strings double as the warning kinds of SceneWarning).
enum class FaceRepair {
  kNone,         // as given
  kRepeated,     // repeated vertices in a row dropped; otherwise as given
  kHoles,        // holes (seams or contours) cut: triangulated, legal input, no warning
  kNonPlanar,    // out of plane beyond the tolerance: triangulated about its best-fit plane
  kCrossing,     // crosses or touches itself, or holes outside it: even-odd triangles
  kDegenerate,   // no area (fewer than 3 distinct points, collinear): dropped
};

struct RepairedFace {
  FaceRepair repair = FaceRepair::kNone;
  // The face's vertices: as given (kNone) or deduplicated, in the order first met.
  std::vector<Vec3> vertices;
  // Empty: use `vertices` as one polygon (kNone, kRepeated). Otherwise the triangles,
  // indices into `vertices`, counter-clockwise about the face's normal (a simple face of
  // more than 256 vertices comes triangulated too, as kNone: the builder's checks are
  // quadratic in the vertex count).
  std::vector<std::array<int, 3>> triangles;
  std::string detail;  // for the warning: what was wrong, with numbers
};

// The SceneWarning kind a repair is reported as; nullptr for none (kNone, kHoles) and for
// kDegenerate, which the loader reports as the face dropped.
const char* RepairWarningKind(FaceRepair repair);

// `contours[0]` is the face (for MGF's f: its vertex list, seams included); any further
// contours are holes in it (MGF's fh), in either orientation. The face's facing is that of
// contours[0] (its Newell normal). Coordinates must be finite.
RepairedFace RepairFace(std::span<const std::vector<Vec3>> contours);

// Remembers faces by their vertex positions, exactly as given, up to where the loop starts:
// a second face with the same vertices in the same cyclic order (the same place, facing the
// same way) is a duplicate. Back-to-back faces (the reverse order) are not.
class DuplicateFaces {
 public:
  // True if an identical face was seen before; remembers this one otherwise.
  bool Seen(std::span<const Vec3> vertices);

 private:
  std::set<std::vector<std::array<double, 3>>> seen_;
};

}  // namespace hrad
