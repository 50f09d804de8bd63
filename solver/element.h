// Mesh elements: the nodes of each patch's quadtree, their coefficient storage and frames.
#pragma once

#include <cstddef>
#include <cstdint>

#include "scenes/scene.h"
#include "solver/allocator.h"
#include "solver/basis.h"

namespace hrad {

inline constexpr int kChannels = 3;
inline constexpr int kMaxLevel = 40;

// One quadtree node. Its coefficient arrays follow the header in memory (see ElementLayout):
// B (total radiosity), unshot (delta-B) and gather (received in the current transfer), each
// kChannels x count floats. Children are 4 contiguous siblings allocated as one block.
struct alignas(8) Element {
  Element* children = nullptr;
  double s0 = 0, t0 = 0;  // reference-domain origin within the patch
  uint8_t level = 0;      // the element is the patch's reference domain scaled by 2^-level
  int8_t sign = 1;        // -1: rotated by 180 degrees (middle child of a triangle)
  uint8_t touched = 0;    // received in the current transfer, itself or below
  uint8_t pad_ = 0;
  // Sum over the leaves below (or this leaf) of their squared unshot coefficients, all
  // channels. With orthonormal bases, this minus the element's own sum of squares is the
  // squared L2 norm of what the element's polynomial misses of its subtree (Parseval).
  float unshot_energy = 0;

  bool IsLeaf() const { return children == nullptr; }
};
static_assert(sizeof(Element) == 32);

// Size and coefficient offsets of the elements of one patch shape at one order.
class ElementLayout {
 public:
  ElementLayout() = default;
  ElementLayout(Shape shape, int order);

  int count() const { return count_; }
  size_t stride() const { return stride_; }
  const Basis& basis() const { return *basis_; }

  float* B(Element* e) const { return Coefficients(e); }
  float* Unshot(Element* e) const { return Coefficients(e) + kChannels * count_; }
  float* Gather(Element* e) const { return Coefficients(e) + 2 * kChannels * count_; }
  const float* B(const Element* e) const { return Coefficients(const_cast<Element*>(e)); }
  const float* Unshot(const Element* e) const { return B(e) + kChannels * count_; }
  Element* Child(const Element* e, int c) const {
    return reinterpret_cast<Element*>(reinterpret_cast<char*>(e->children) + c * stride_);
  }

 private:
  static float* Coefficients(Element* e) {
    return reinterpret_cast<float*>(reinterpret_cast<char*>(e) + sizeof(Element));
  }
  const Basis* basis_ = nullptr;
  int count_ = 0;
  size_t stride_ = 0;
};

// Geometry of a patch, cached once: the solver's view of a scene Patch.
struct PatchGeometry {
  Shape shape = Shape::kParallelogram;
  Vec3 origin, edge_u, edge_v, normal;
  double area = 0;
  double diameter = 0;
  // Inverse Gram matrix of (edge_u, edge_v): maps in-plane offsets to (s, t).
  double inv_gram[3] = {0, 0, 0};  // [uu, uv, vv] of the inverse

  explicit PatchGeometry(const Patch& p);
  PatchGeometry() = default;
  Vec3 Point(double s, double t) const { return origin + edge_u * s + edge_v * t; }
  // Reference coordinates of the projection of p onto the patch's plane.
  void Project(const Vec3& p, double* s, double* t) const;
};

// The world-space map of one element: point(s', t') = origin + u s' + v t'.
struct ElementFrame {
  Vec3 origin, u, v;
  double area = 0;
  double diameter = 0;

  ElementFrame(const PatchGeometry& g, const Element& e);
  Vec3 Point(double s, double t) const { return origin + u * s + v * t; }
  Vec3 Centroid(Shape shape) const {
    return shape == Shape::kTriangle ? Point(1.0 / 3, 1.0 / 3) : Point(0.5, 0.5);
  }
  // Largest distance from the centroid to a point of the element: half the longer diagonal
  // of a parallelogram; for a triangle two thirds of its longest median, at most 2/3 of the
  // longest side.
  double Radius(Shape shape) const { return (shape == Shape::kTriangle ? 2.0 / 3 : 0.5) * diameter; }
};

// Sum of squares of n coefficients.
double SquaredNorm(const float* v, int n);

// A new root element covering the whole patch with zero coefficients.
Element* NewRoot(const ElementLayout& layout, ElementAllocator& alloc);

// Creates the 4 children of a leaf: geometry from the two-scale maps, B and unshot pushed
// (exact, the leaf's polynomials restricted), gather zero.
void Subdivide(Element* e, Shape shape, const ElementLayout& layout, ElementAllocator& alloc);

// Returns every element below `root`, and the root, to the allocators that made them.
void FreeHierarchy(Element* root, const ElementLayout& layout);

// Counts of nodes and leaves below and including `root`.
struct HierarchyCounts {
  int64_t elements = 0;
  int64_t leaves = 0;
};
HierarchyCounts CountHierarchy(const Element* root, const ElementLayout& layout);

// Element coordinates (s', t') of a patch point (s, t) inside element e.
inline void PatchToElement(const Element& e, double s, double t, double* es, double* et) {
  const double inv = static_cast<double>(e.sign) * static_cast<double>(1ull << e.level);
  *es = (s - e.s0) * inv;
  *et = (t - e.t0) * inv;
}

// The leaf containing patch point (s, t), descending from root.
const Element* FindLeaf(const Element* root, Shape shape, const ElementLayout& layout, double s,
                        double t);

// The element of `root`'s hierarchy that occupies the same place as `e` (same level, same
// origin), or null where that hierarchy is coarser there.
const Element* FindCounterpart(const Element* root, Shape shape, const ElementLayout& layout,
                               const Element& e);

// Whether the element of `root`'s hierarchy at e's place has children. Safe while another
// thread holding that hierarchy's receiver lock subdivides it: Subdivide and CopyChildren
// publish a block's children with a release store, read here with acquire loads (a lure's
// transfer reads its receiver's subdivision this way, TransferContext::receiver_source).
bool CounterpartSubdivided(const Element* root, Shape shape, const ElementLayout& layout,
                           const Element& e);

// A lazy copy of `source`: its root alone (coefficients, no children), from `alloc`. A
// transfer shooting from it takes lower levels from `source` on demand
// (TransferContext::emitter_source).
Element* CopyRoot(const Element* source, const ElementLayout& layout, ElementAllocator& alloc);

// A copy of a whole hierarchy, every block from `alloc`.
Element* DeepCopyHierarchy(const Element* root, const ElementLayout& layout,
                           ElementAllocator& alloc);

// Copies the 4 children of `source` (geometry and coefficients, not their children) as the
// new children of the leaf `e`.
void CopyChildren(Element* e, const Element& source, const ElementLayout& layout,
                  ElementAllocator& alloc);

}  // namespace hrad

namespace hrad {

// Calls f(const Element&) for every leaf below root, in a fixed order.
template <typename F>
void VisitLeaves(const Element* root, const ElementLayout& layout, F&& f) {
  const Element* stack[4 * kMaxLevel + 8];
  int top = 0;
  stack[top++] = root;
  while (top > 0) {
    const Element* e = stack[--top];
    if (e->IsLeaf()) {
      f(*e);
      continue;
    }
    for (int c = kChildren - 1; c >= 0; --c) stack[top++] = layout.Child(e, c);
  }
}

}  // namespace hrad
