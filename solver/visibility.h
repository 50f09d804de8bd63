// Visibility between points of the scene: one Embree 3 scene, built once, queried from any
// thread (Embree scenes are read-only after commit).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "scenes/scene.h"

typedef struct RTCDeviceTy* RTCDevice;
typedef struct RTCSceneTy* RTCScene;

namespace hrad {

// One segment to test: from x to y; hits on the patches `ignore_a` and `ignore_b` (the two
// patches the segment joins), or on any patch whose plane passes through either end, are not
// occluders, so no offset tuning is needed.
struct Segment {
  Vec3 x, y;
};

struct RayHit {
  bool hit = false;
  int patch = -1;
  double t = 0;      // distance along the normalised direction
  bool front = false;  // the ray met the patch's front (lit) side
};

class Visibility {
 public:
  struct Plane {
    Vec3 normal;
    double offset = 0;  // normal . p for the plane's points p
  };

  explicit Visibility(const Scene& scene);
  ~Visibility();
  Visibility(const Visibility&) = delete;
  Visibility& operator=(const Visibility&) = delete;

  // blocked[i] = 1 if something other than the two given patches lies on segment i.
  void Occluded(std::span<const Segment> segments, int ignore_a, int ignore_b,
                uint8_t* blocked) const;
  bool Occluded(const Vec3& x, const Vec3& y, int ignore_a, int ignore_b) const;

  // First surface along a ray (for rendering).
  RayHit Intersect(const Vec3& origin, const Vec3& direction) const;
  // The patch each ray (origin, direction) meets first, ignoring `ignore` (-1 for none),
  // and the distance along the normalised direction (if `distance` is not null).
  void FirstPatches(std::span<const Segment> rays, int ignore, int* patch,
                    float* distance = nullptr) const;

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<Vec3> normals_;
  std::vector<Plane> planes_;  // per patch
  double tolerance_ = 0;       // kCoplanarTolerance times the scene's diagonal
};

}  // namespace hrad
