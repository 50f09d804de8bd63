// Face repair: exact duplicates merged, consecutive repeats dropped, and any face the scene
// builder would refuse triangulated by CGAL's constrained Delaunay triangulation in its
// best-fit plane, the inside chosen by the even-odd rule over the contours' edges (an edge
// walked twice, a seam, cancels out).
#include "scenes/face_repair.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <tuple>
#include <utility>

#include "scenes/scene.h"

namespace hrad {
namespace {

struct VertexInfo {
  int index = -1;  // into RepairedFace::vertices; -1: made by the triangulation
};
struct FaceInfo {
  int nesting = -1;  // constrained edges crossed from outside
};
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: constraints may cross (a face crossing itself); crossings get new
// vertices.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

// Nesting depth of every face: 0 outside, +1 across each constrained edge.
void MarkNesting(Cdt& cdt) {
  for (Cdt::Face_handle f : cdt.all_face_handles()) f->info().nesting = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> seeds{{cdt.infinite_face(), 0}};
  while (!seeds.empty()) {
    auto [start, level] = seeds.front();
    seeds.pop_front();
    if (start->info().nesting != -1) continue;
    std::deque<Cdt::Face_handle> queue{start};
    start->info().nesting = level;
    while (!queue.empty()) {
      const Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained({f, i})) {
          seeds.push_back({n, level + 1});
        } else {
          n->info().nesting = level;
          queue.push_back(n);
        }
      }
    }
  }
}

double Diagonal(std::span<const Vec3> v) {
  Bounds3 b;
  for (const Vec3& p : v) b.Add(p);
  return b.Diagonal();
}

}  // namespace

RepairedFace RepairFace(std::span<const std::vector<Vec3>> contours) {
  RepairedFace out;
  std::vector<Vec3> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  // The diameter sets the tolerances; past a few hundred vertices the bounding box's
  // diagonal (within a factor sqrt 3) keeps this linear.
  const double d = all.size() <= 256 ? Diameter(all) : Diagonal(all);

  // Identical points are one vertex (seams name a vertex twice); neighbours closer than the
  // builder's coincidence tolerance are one too.
  std::map<std::tuple<double, double, double>, int> by_position;
  std::vector<std::vector<int>> loops;
  bool repeated = false;
  for (const auto& c : contours) {
    std::vector<int> loop;
    for (const Vec3& p : c) {
      const auto [it, added] =
          by_position.try_emplace({p.x, p.y, p.z}, static_cast<int>(out.vertices.size()));
      if (added) out.vertices.push_back(p);
      const int i = it->second;
      if (!loop.empty() &&
          (i == loop.back() || Length(out.vertices[i] - out.vertices[loop.back()]) <=
                                   kCoincidentTolerance * d)) {
        repeated = true;
        continue;
      }
      loop.push_back(i);
    }
    while (loop.size() > 1 &&
           (loop.front() == loop.back() || Length(out.vertices[loop.front()] -
                                                  out.vertices[loop.back()]) <=
                                               kCoincidentTolerance * d)) {
      loop.pop_back();
      repeated = true;
    }
    if (!loop.empty()) loops.push_back(std::move(loop));
  }

  bool seams = contours.size() > 1;
  if (loops.size() == 1) {
    std::vector<int> sorted = loops[0];
    std::sort(sorted.begin(), sorted.end());
    seams = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
  }
  if (loops.size() == 1 && !seams) {
    std::vector<Vec3> polygon;
    for (int i : loops[0]) polygon.push_back(out.vertices[i]);
    const auto issue = CheckPolygon(polygon);
    if (!issue) {
      out.vertices = std::move(polygon);
      out.repair = repeated ? FaceRepair::kRepeated : FaceRepair::kNone;
      if (repeated) out.detail = "repeated vertices dropped";
      return out;
    }
  }
  if (loops.empty() || out.vertices.size() < 3 || !(d > 0)) {
    out.repair = FaceRepair::kDegenerate;
    out.detail = "fewer than 3 distinct vertices";
    out.vertices.clear();
    return out;
  }

  // The plane: the face's own (contours[0], seams and all) Newell normal, through the
  // centroid of its vertices.
  std::vector<Vec3> outer;
  for (int i : loops[0]) outer.push_back(out.vertices[i]);
  Vec3 normal = NewellNormal(outer);
  if (!(Length(normal) > kZeroAreaTolerance * d * d)) {
    out.repair = FaceRepair::kDegenerate;
    out.detail = "zero area (its vertices are collinear, or its lobes cancel out)";
    out.vertices.clear();
    return out;
  }
  normal = Normalize(normal);
  const Vec3 axis = std::fabs(normal.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = Normalize(Cross(axis, normal));
  const Vec3 w = Cross(normal, u);  // (u, w, normal) is right-handed
  Vec3 centre;
  for (const Vec3& p : out.vertices) centre += p;
  centre = centre / static_cast<double>(out.vertices.size());
  double off_plane = 0;
  for (const Vec3& p : out.vertices) off_plane = std::max(off_plane, std::fabs(Dot(p - centre, normal)));
  const bool planar = off_plane <= PlanarityTolerance(out.vertices, d);

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handle(out.vertices.size());
  for (size_t i = 0; i < out.vertices.size(); ++i) {
    const Vec3 q = out.vertices[i] - centre;
    handle[i] = cdt.insert(Cdt::Point(Dot(q, u), Dot(q, w)));
    if (handle[i]->info().index < 0) handle[i]->info().index = static_cast<int>(i);
  }
  // Each undirected edge counted over every contour; walked an even number of times, it
  // bounds nothing.
  std::map<std::pair<Cdt::Vertex_handle, Cdt::Vertex_handle>, int> edges;
  for (const auto& loop : loops) {
    for (size_t k = 0; k < loop.size(); ++k) {
      Cdt::Vertex_handle a = handle[loop[k]], b = handle[loop[(k + 1) % loop.size()]];
      if (a == b) continue;
      if (b < a) std::swap(a, b);
      ++edges[{a, b}];
    }
  }
  for (const auto& [edge, count] : edges) {
    if (count % 2 == 1) cdt.insert_constraint(edge.first, edge.second);
  }
  MarkNesting(cdt);

  bool crossing = false;
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    if (f->info().nesting % 2 != 1) continue;
    std::array<int, 3> t;
    for (int k = 0; k < 3; ++k) {
      VertexInfo& info = f->vertex(k)->info();
      if (info.index < 0) {  // where constraints cross: a new vertex, in the plane
        crossing = true;
        const Cdt::Point& p = f->vertex(k)->point();
        info.index = static_cast<int>(out.vertices.size());
        out.vertices.push_back(centre + u * p.x() + w * p.y());
      }
      t[k] = info.index;
    }
    const double a =
        0.5 * Length(Cross(out.vertices[t[1]] - out.vertices[t[0]], out.vertices[t[2]] - out.vertices[t[0]]));
    const double td = Diameter(std::array<Vec3, 3>{out.vertices[t[0]], out.vertices[t[1]], out.vertices[t[2]]});
    if (!(a > kZeroAreaTolerance * td * td)) continue;  // the builder's own zero-area rule
    out.triangles.push_back(t);
  }
  if (out.triangles.empty()) {
    out.repair = FaceRepair::kDegenerate;
    out.detail = "zero area";
    out.vertices.clear();
    return out;
  }
  if (!planar) {
    out.repair = FaceRepair::kNonPlanar;
    out.detail = "not planar: a vertex is " + FormatNumber(off_plane, 3) +
                 " from the best-fit plane (tolerance " +
                 FormatNumber(PlanarityTolerance(out.vertices, d), 3) + "); split into " +
                 std::to_string(out.triangles.size()) + " triangles";
  } else if (crossing || (!seams && loops.size() == 1)) {
    out.repair = FaceRepair::kCrossing;
    out.detail = "crosses or touches itself; split into " + std::to_string(out.triangles.size()) +
                 " triangles by the even-odd rule";
  } else {
    out.repair = FaceRepair::kHoles;
    out.detail = "holes cut; " + std::to_string(out.triangles.size()) + " triangles";
  }
  return out;
}

const char* RepairWarningKind(FaceRepair repair) {
  switch (repair) {
    case FaceRepair::kRepeated: return "repeated-vertex";
    case FaceRepair::kNonPlanar: return "non-planar";
    case FaceRepair::kCrossing: return "self-crossing";
    default: return nullptr;
  }
}

bool DuplicateFaces::Seen(std::span<const Vec3> vertices) {
  std::vector<std::array<double, 3>> key;
  for (const Vec3& p : vertices) key.push_back({p.x, p.y, p.z});
  if (key.empty()) return false;
  std::rotate(key.begin(), std::min_element(key.begin(), key.end()), key.end());
  return !seen_.insert(std::move(key)).second;
}

}  // namespace hrad
