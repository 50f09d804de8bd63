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
#include <exception>
#include <map>
#include <string>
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

// Faces up to this many vertices take the builder's (quadratic) checks; larger ones are
// triangulated in O(n log n).
constexpr size_t kSmallFace = 256;

double Diagonal(std::span<const Vec3> v) {
  Bounds3 b;
  for (const Vec3& p : v) b.Add(p);
  return b.Diagonal();
}

}  // namespace

namespace {

RepairedFace Dropped(const std::string& why) {
  RepairedFace out;
  out.repair = FaceRepair::kDegenerate;
  out.detail = why;
  return out;
}

// The builder's verdict on one triangle (zero area, coincident corners, folded).
bool Valid(const Vec3& a, const Vec3& b, const Vec3& c) {
  return !CheckPolygon(std::array<Vec3, 3>{a, b, c});
}

}  // namespace

RepairedFace RepairFace(std::span<const std::vector<Vec3>> contours) {
  std::vector<Vec3> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  // The diameter sets the tolerances; past a few hundred vertices the bounding box's
  // diagonal (within a factor sqrt 3) keeps this linear.
  const double d = all.size() <= kSmallFace ? Diameter(all) : Diagonal(all);
  if (!std::isfinite(d)) return Dropped("coordinates too large to measure");
  if (!(d > 0)) return Dropped("fewer than 3 distinct vertices");

  // Identical points are one vertex (seams name a vertex twice); neighbours in a contour
  // closer than the builder's coincidence tolerance are one too. Indices into `unique`.
  std::vector<Vec3> unique;
  std::map<std::tuple<double, double, double>, int> by_position;
  std::vector<std::vector<int>> loops;
  bool repeated = false;
  const auto near = [&](int i, int j) {
    return i == j || Length(unique[i] - unique[j]) <= kCoincidentTolerance * d;
  };
  // Small faces (nearly all) look their points up linearly; large ones in a map.
  const bool small = all.size() <= 16;
  const auto index_of = [&](const Vec3& p) {
    if (small) {
      for (size_t i = 0; i < unique.size(); ++i)
        if (unique[i] == p) return static_cast<int>(i);
      unique.push_back(p);
      return static_cast<int>(unique.size()) - 1;
    }
    const auto [it, added] = by_position.try_emplace({p.x, p.y, p.z}, static_cast<int>(unique.size()));
    if (added) unique.push_back(p);
    return it->second;
  };
  for (const auto& c : contours) {
    std::vector<int> loop;
    for (const Vec3& p : c) {
      const int i = index_of(p);
      if (!loop.empty() && near(i, loop.back())) {
        repeated = true;
        continue;
      }
      loop.push_back(i);
    }
    while (loop.size() > 1 && near(loop.front(), loop.back())) {
      loop.pop_back();
      repeated = true;
    }
    if (loop.size() >= 3) {
      loops.push_back(std::move(loop));
    } else if (!loop.empty() && loops.empty()) {
      return Dropped("fewer than 3 distinct vertices");
    }
  }
  if (loops.empty()) return Dropped("fewer than 3 distinct vertices");

  // Only the vertices some loop uses, in the order first met.
  RepairedFace out;
  {
    std::vector<int> renumber(unique.size(), -1);
    for (auto& loop : loops) {
      for (int& i : loop) {
        if (renumber[i] < 0) {
          renumber[i] = static_cast<int>(out.vertices.size());
          out.vertices.push_back(unique[i]);
        }
        i = renumber[i];
      }
    }
  }
  bool seams = loops.size() > 1;
  if (!seams) {
    std::vector<int> sorted = loops[0];
    std::sort(sorted.begin(), sorted.end());
    seams = std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
  }
  // A simple face the builder takes as it is (its own checks are quadratic: large faces go
  // through the triangulation, which is not).
  if (!seams && loops[0].size() <= kSmallFace && !CheckPolygon(out.vertices)) {
    out.repair = repeated ? FaceRepair::kRepeated : FaceRepair::kNone;
    if (repeated) out.detail = "repeated vertices dropped";
    return out;
  }

  // The plane: the face's own (its first contour's, seams and all) Newell normal, through
  // the centroid of its vertices.
  std::vector<Vec3> outer;
  for (int i : loops[0]) outer.push_back(out.vertices[i]);
  Vec3 normal = NewellNormal(outer);
  if (!(Length(normal) > kZeroAreaTolerance * d * d)) {
    return Dropped("zero area (its vertices are collinear, or its lobes cancel out)");
  }
  // The area the contours enclose: the first's (seams cancel in its Newell sum) less the
  // holes', whichever way round they are given.
  double expected = 0.5 * Length(normal);
  for (size_t k = 1; k < loops.size(); ++k) {
    std::vector<Vec3> hole;
    for (int i : loops[k]) hole.push_back(out.vertices[i]);
    expected -= 0.5 * Length(NewellNormal(hole));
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
  const double tolerance = PlanarityTolerance(out.vertices, d);
  const bool planar = off_plane <= tolerance;

  bool crossing = false;
  double area = 0;
  try {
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
      const Vec3 &a = out.vertices[t[0]], &b = out.vertices[t[1]], &c = out.vertices[t[2]];
      if (!Valid(a, b, c)) continue;  // a sliver the builder would refuse
      out.triangles.push_back(t);
      area += 0.5 * Length(Cross(b - a, c - a));
    }
  } catch (const std::exception& e) {  // CGAL's precondition failures: numerically hopeless
    return Dropped(std::string("could not be triangulated (") + e.what() + ")");
  }
  if (out.triangles.empty()) return Dropped("zero area");

  const std::string pieces = std::to_string(out.triangles.size()) + " triangles";
  // Holes outside the face, or contours crossing each other, enclose by the even-odd rule
  // another area than the contours' own: say so.
  const bool area_differs = planar && std::fabs(area - expected) > 1e-6 * std::fabs(expected);
  if (!planar) {
    out.repair = FaceRepair::kNonPlanar;
    out.detail = "not planar: a vertex is " + FormatNumber(off_plane, 3) +
                 " from the best-fit plane (tolerance " + FormatNumber(tolerance, 3) +
                 "); split into " + pieces;
  } else if (crossing || area_differs || (!seams && loops[0].size() <= kSmallFace)) {
    out.repair = FaceRepair::kCrossing;
    out.detail = "crosses or touches itself";
    if (area_differs) {
      out.detail += " (area " + FormatNumber(area, 4) + " by the even-odd rule, its contours " +
                    FormatNumber(expected, 4) + ")";
    }
    out.detail += "; split into " + pieces + " by the even-odd rule";
  } else {
    out.repair = seams ? FaceRepair::kHoles : FaceRepair::kNone;
    out.detail = seams ? "holes cut; " + pieces : pieces;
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
