// Embree 3 back end: all patches in one quad geometry (triangles as degenerate quads).
#include "solver/visibility.h"

#include <embree3/rtcore.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/check.h"

namespace hrad {
namespace {

// A ray from origin along direction (not normalised: t is in its units), over [tnear, tfar].
RTCRay MakeRay(const Vec3& origin, const Vec3& direction, float tnear, float tfar) {
  RTCRay r;
  r.org_x = static_cast<float>(origin.x);
  r.org_y = static_cast<float>(origin.y);
  r.org_z = static_cast<float>(origin.z);
  r.dir_x = static_cast<float>(direction.x);
  r.dir_y = static_cast<float>(direction.y);
  r.dir_z = static_cast<float>(direction.z);
  r.tnear = tnear;
  r.tfar = tfar;
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
  return r;
}

// A closest-hit query from origin along direction, to infinity.
RTCRayHit MakeRayHit(const Vec3& origin, const Vec3& direction) {
  RTCRayHit rh;
  rh.ray = MakeRay(origin, direction, 0, INFINITY);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// A hit on a patch whose plane passes this close to a segment's end (relative to the
// scene's size) is the end's own surface or one coplanar with it: it cannot occlude a segment
// that leaves that plane there. Anything farther counts, however close (a rug a micrometre
// above the floor it lies on): no share of the segment is trimmed off its ends.
constexpr double kCoplanarTolerance = 1e-7;

struct IgnoreContext {
  RTCIntersectContext context;  // must be first: Embree passes this pointer back
  unsigned ignore_a;
  unsigned ignore_b;
  const Segment* segments;        // of this batch, indexed by the ray's id
  bool segment_ends;              // segments end at y; else y is a direction (origin only)
  const Visibility::Plane* planes;
  double tolerance;
};

void IgnoreFilter(const RTCFilterFunctionNArguments* args) {
  const auto* ctx = reinterpret_cast<const IgnoreContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    if (prim == ctx->ignore_a || prim == ctx->ignore_b) {
      args->valid[i] = 0;
      continue;
    }
    const Segment& seg = ctx->segments[RTCRayN_id(args->ray, args->N, i)];
    const Visibility::Plane& pl = ctx->planes[prim];
    if (std::fabs(Dot(pl.normal, seg.x) - pl.offset) < ctx->tolerance ||
        (ctx->segment_ends && std::fabs(Dot(pl.normal, seg.y) - pl.offset) < ctx->tolerance))
      args->valid[i] = 0;
  }
}

void ErrorCallback(void*, RTCError code, const char* message) {
  // Embree errors here are programming errors (bad buffers, misuse), never user input.
  HRAD_CHECK_MSG(code == RTC_ERROR_NONE, std::string("Embree: ") + (message ? message : "?"));
}

}  // namespace

Visibility::Visibility(const Scene& scene) {
  // No thread count: Embree would cap oneTBB's parallelism for the whole process to it (a
  // tbb::global_control), starving the tbb scheduler. The build is kept on one thread by
  // its own arena instead (below), as "threads=1" did.
  device_ = rtcNewDevice(nullptr);
  if (device_ == nullptr) throw std::runtime_error("cannot create an Embree device");
  rtcSetDeviceErrorFunction(device_, ErrorCallback, nullptr);
  scene_ = rtcNewScene(device_);
  // Not RTC_SCENE_FLAG_ROBUST: watertight traversal costs about 20 % here, and segments
  // between surface points do not need it (their own patches are filtered out).
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

  const size_t n = scene.patches.size();
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_QUAD);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 4 * n));
  auto* quads = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), n));
  normals_.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Patch& p = scene.patches[i];
    const auto c = p.Corners();  // a triangle repeats its last corner: a degenerate quad
    for (int k = 0; k < 4; ++k) {
      vertices[12 * i + 3 * k + 0] = static_cast<float>(c[k].x);
      vertices[12 * i + 3 * k + 1] = static_cast<float>(c[k].y);
      vertices[12 * i + 3 * k + 2] = static_cast<float>(c[k].z);
      quads[4 * i + k] = static_cast<unsigned>(4 * i + k);
    }
    normals_.push_back(p.Normal());
    planes_.push_back({p.Normal(), Dot(p.Normal(), p.origin)});
  }
  tolerance_ = kCoplanarTolerance * scene.Bounds().Diagonal();
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  tbb::task_arena(1).execute([&] { rtcCommitScene(scene_); });
}

Visibility::~Visibility() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void Visibility::Occluded(std::span<const Segment> segments, int ignore_a, int ignore_b,
                          uint8_t* blocked) const {
  IgnoreContext ctx;
  rtcInitIntersectContext(&ctx.context);
  ctx.context.filter = IgnoreFilter;
  ctx.ignore_a = static_cast<unsigned>(ignore_a);
  ctx.ignore_b = static_cast<unsigned>(ignore_b);
  ctx.segment_ends = true;
  ctx.planes = planes_.data();
  ctx.tolerance = tolerance_;
  constexpr size_t kBatch = 64;
  RTCRay rays[kBatch];
  for (size_t base = 0; base < segments.size(); base += kBatch) {
    const size_t m = std::min(kBatch, segments.size() - base);
    ctx.segments = segments.data() + base;
    for (size_t i = 0; i < m; ++i) {
      const Segment& s = segments[base + i];
      rays[i] = MakeRay(s.x, s.y - s.x, 0.0f, 1.0f);
      rays[i].id = static_cast<unsigned>(i);
    }
    rtcOccluded1M(scene_, &ctx.context, rays, static_cast<unsigned>(m), sizeof(RTCRay));
    for (size_t i = 0; i < m; ++i) blocked[base + i] = rays[i].tfar < 0 ? 1 : 0;
  }
}

bool Visibility::Occluded(const Vec3& x, const Vec3& y, int ignore_a, int ignore_b) const {
  const Segment s{x, y};
  uint8_t blocked = 0;
  Occluded(std::span<const Segment>(&s, 1), ignore_a, ignore_b, &blocked);
  return blocked != 0;
}

void Visibility::FirstPatches(std::span<const Segment> rays, int ignore, int* patch,
                              float* distance) const {
  IgnoreContext ctx;
  rtcInitIntersectContext(&ctx.context);
  ctx.context.filter = IgnoreFilter;
  ctx.ignore_a = ctx.ignore_b = static_cast<unsigned>(ignore);
  ctx.segment_ends = false;
  ctx.planes = planes_.data();
  ctx.tolerance = tolerance_;
  constexpr size_t kBatch = 64;
  RTCRayHit rh[kBatch];
  for (size_t base = 0; base < rays.size(); base += kBatch) {
    const size_t m = std::min(kBatch, rays.size() - base);
    ctx.segments = rays.data() + base;
    for (size_t i = 0; i < m; ++i) {
      const Segment& s = rays[base + i];  // x: origin, y: direction
      rh[i] = MakeRayHit(s.x, s.y);
      rh[i].ray.id = static_cast<unsigned>(i);
    }
    rtcIntersect1M(scene_, &ctx.context, rh, static_cast<unsigned>(m), sizeof(RTCRayHit));
    for (size_t i = 0; i < m; ++i) {
      const bool hit = rh[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
      patch[base + i] = hit ? static_cast<int>(rh[i].hit.primID) : -1;
      if (distance) distance[base + i] = hit ? rh[i].ray.tfar : INFINITY;
    }
  }
}

RayHit Visibility::Intersect(const Vec3& origin, const Vec3& direction) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  const Vec3 d = Normalize(direction);
  RTCRayHit rh = MakeRayHit(origin, d);
  rtcIntersect1(scene_, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.patch = static_cast<int>(rh.hit.primID);
  out.t = rh.ray.tfar;
  out.front = Dot(d, normals_[out.patch]) < 0;
  return out;
}

}  // namespace hrad
