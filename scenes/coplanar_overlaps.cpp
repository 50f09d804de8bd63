#include "scenes/coplanar_overlaps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hrad {
namespace {

struct PlaneKey {
  int patch;
  Vec3 normal;
  double offset;  // normal . origin
};

// Convex polygon clipping in 2D (Sutherland-Hodgman): the part of `subject` inside the
// counter-clockwise convex `clip`.
using Poly2 = std::vector<std::array<double, 2>>;

double Cross2(const std::array<double, 2>& a, const std::array<double, 2>& b,
              const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

Poly2 Clip(Poly2 subject, const Poly2& clip) {
  for (size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const auto& a = clip[i];
    const auto& b = clip[(i + 1) % clip.size()];
    Poly2 out;
    for (size_t j = 0; j < subject.size(); ++j) {
      const auto& p = subject[j];
      const auto& q = subject[(j + 1) % subject.size()];
      const double dp = Cross2(a, b, p), dq = Cross2(a, b, q);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) {
        const double t = dp / (dp - dq);
        out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
      }
    }
    subject = std::move(out);
  }
  return subject;
}

double Area2(const Poly2& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - u[1] * v[0];
  }
  return 0.5 * a;
}

// The patch's corners in the 2D frame (e1, e2) of a plane with normal n: counter-clockwise
// seen from the front, since e1 x e2 = n.
Poly2 Project(const Patch& p, const Vec3& e1, const Vec3& e2) {
  Poly2 out;
  const auto corners = p.Corners();
  for (int k = 0; k < p.CornerCount(); ++k) out.push_back({Dot(corners[k], e1), Dot(corners[k], e2)});
  return out;
}

double OverlapArea(const Patch& a, const Patch& b, const Vec3& n) {
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e1 = Normalize(Cross(helper, n));
  const Vec3 e2 = Cross(n, e1);
  return std::abs(Area2(Clip(Project(a, e1, e2), Project(b, e1, e2))));
}

Bounds3 PatchBounds(const Patch& p) {
  Bounds3 b;
  const auto corners = p.Corners();
  for (int k = 0; k < p.CornerCount(); ++k) b.Add(corners[k]);
  return b;
}

bool BoundsOverlap(const Bounds3& a, const Bounds3& b, double pad) {
  return a.lo.x <= b.hi.x + pad && b.lo.x <= a.hi.x + pad && a.lo.y <= b.hi.y + pad &&
         b.lo.y <= a.hi.y + pad && a.lo.z <= b.hi.z + pad && b.lo.z <= a.hi.z + pad;
}

}  // namespace

int LiftCoplanarOverlaps(Scene& scene, std::vector<SceneWarning>* warnings) {
  const double diagonal = scene.Bounds().Diagonal();
  if (!(diagonal > 0)) return 0;
  const double tol = kCoplanarOverlapTolerance * diagonal;
  const double cos_tol = std::cos(1e-6);

  // Patches sorted by plane offset along their normal's dominant axis (sign included), so
  // candidates for one plane are neighbours in the list.
  std::vector<PlaneKey> keys;
  keys.reserve(scene.patches.size());
  for (int i = 0; i < static_cast<int>(scene.patches.size()); ++i) {
    const Patch& p = scene.patches[i];
    const Vec3 n = p.Normal();
    keys.push_back({i, n, Dot(n, p.origin)});
  }
  auto axis = [](const Vec3& n) {
    const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
    const int a = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
    const double c = a == 0 ? n.x : (a == 1 ? n.y : n.z);
    return 2 * a + (c < 0 ? 1 : 0);
  };
  std::sort(keys.begin(), keys.end(), [&](const PlaneKey& a, const PlaneKey& b) {
    const int xa = axis(a.normal), xb = axis(b.normal);
    return xa != xb ? xa < xb : a.offset < b.offset;
  });

  std::vector<double> surface_area(scene.surfaces.size(), 0.0);
  for (const Patch& p : scene.patches) surface_area[p.surface] += p.Area();
  // For each surface to lift: the larger surface it overlaps and that surface's plane.
  struct Lift {
    int over = -1;
    Vec3 normal;
    double offset = 0;
  };
  std::vector<Lift> lift(scene.surfaces.size());

  // Clusters of keys whose offsets chain within the tolerance; inside one, a sweep along an
  // in-plane axis over the patches' bounds (tiles in a grid meet only their own column).
  std::vector<Bounds3> bounds(scene.patches.size());
  for (size_t i = 0; i < scene.patches.size(); ++i) bounds[i] = PatchBounds(scene.patches[i]);
  auto coord = [](const Vec3& v, int a) { return a == 0 ? v.x : (a == 1 ? v.y : v.z); };
  auto consider = [&](const PlaneKey& ka, const PlaneKey& kb) {
    const Patch& pa = scene.patches[ka.patch];
    const Patch& pb = scene.patches[kb.patch];
    if (pa.surface == pb.surface) return;
    if (std::abs(ka.offset - kb.offset) > tol + 1e-6 * diagonal) return;
    if (Dot(ka.normal, kb.normal) < cos_tol) return;
    if (!BoundsOverlap(bounds[ka.patch], bounds[kb.patch], tol)) return;
    const auto corners = pb.Corners();
    for (int k = 0; k < pb.CornerCount(); ++k)
      if (std::abs(Dot(ka.normal, corners[k]) - ka.offset) > tol) return;
    if (OverlapArea(pa, pb, ka.normal) <= 1e-6 * std::min(pa.Area(), pb.Area())) return;
    const int sa = pa.surface, sb = pb.surface;
    const bool a_moves = surface_area[sa] < surface_area[sb] ||
                         (surface_area[sa] == surface_area[sb] && sa > sb);
    const int mover = a_moves ? sa : sb;
    const int other = a_moves ? sb : sa;
    const PlaneKey& plane = a_moves ? kb : ka;
    if (lift[mover].over < 0 || surface_area[other] > surface_area[lift[mover].over])
      lift[mover] = {other, plane.normal, plane.offset};
  };
  std::vector<PlaneKey> cluster;
  for (size_t begin = 0; begin < keys.size();) {
    size_t end = begin + 1;
    while (end < keys.size() && axis(keys[end].normal) == axis(keys[begin].normal) &&
           keys[end].offset - keys[end - 1].offset <= tol + 1e-6 * diagonal)
      ++end;
    if (end - begin > 1) {
      const int u = (axis(keys[begin].normal) / 2 + 1) % 3;  // an axis in the plane
      cluster.assign(keys.begin() + begin, keys.begin() + end);
      std::sort(cluster.begin(), cluster.end(), [&](const PlaneKey& a, const PlaneKey& b) {
        return coord(bounds[a.patch].lo, u) < coord(bounds[b.patch].lo, u);
      });
      for (size_t i = 0; i < cluster.size(); ++i) {
        const double reach = coord(bounds[cluster[i].patch].hi, u) + tol;
        for (size_t j = i + 1; j < cluster.size(); ++j) {
          if (coord(bounds[cluster[j].patch].lo, u) > reach) break;
          consider(cluster[i], cluster[j]);
        }
      }
    }
    begin = end;
  }

  int lifted = 0;
  for (int s = 0; s < static_cast<int>(scene.surfaces.size()); ++s) {
    if (lift[s].over < 0) continue;
    Surface& surface = scene.surfaces[s];
    // Move every vertex to kDecalLift in front of the larger surface's plane.
    const Vec3 n = lift[s].normal;
    double height = -INFINITY;
    for (int p = surface.first_patch; p < surface.first_patch + surface.patch_count; ++p) {
      const auto corners = scene.patches[p].Corners();
      for (int k = 0; k < scene.patches[p].CornerCount(); ++k)
        height = std::max(height, Dot(n, corners[k]) - lift[s].offset);
    }
    const Vec3 shift = n * (kDecalLift * diagonal - height);
    for (int p = surface.first_patch; p < surface.first_patch + surface.patch_count; ++p)
      scene.patches[p].origin = scene.patches[p].origin + shift;
    for (Vec3& v : surface.vertices) v = v + shift;
    ++lifted;
    if (warnings != nullptr) {
      char lifted_by[32];
      std::snprintf(lifted_by, sizeof lifted_by, "%.3g", Length(shift));
      std::string w = "surface '";
      w.append(surface.name).append("' overlaps '").append(scene.surfaces[lift[s].over].name);
      w.append("' in its plane: lifted ").append(lifted_by).append(" m along its normal");
      warnings->push_back({"coplanar-overlap", std::move(w)});
    }
  }
  return lifted;
}

}  // namespace hrad
