// Element layout, frames, subdivision and traversal helpers.
#include "solver/element.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <new>

#include "solver/check.h"

namespace hrad {

ElementLayout::ElementLayout(Shape shape, int order)
    : basis_(&Basis::Get(shape, order)), count_(BasisCount(shape, order)) {
  const size_t coeff_bytes = sizeof(float) * 3 * kChannels * static_cast<size_t>(count_);
  stride_ = (sizeof(Element) + coeff_bytes + 7) & ~size_t{7};
}

PatchGeometry::PatchGeometry(const Patch& p)
    : shape(p.shape), origin(p.origin), edge_u(p.edge_u), edge_v(p.edge_v) {
  normal = p.Normal();
  area = p.Area();
  double d = 0;
  const auto corners = p.Corners();
  for (int i = 0; i < p.CornerCount(); ++i)
    for (int j = i + 1; j < p.CornerCount(); ++j) d = std::max(d, Length(corners[i] - corners[j]));
  diameter = d;
  const double uu = Dot(edge_u, edge_u), uv = Dot(edge_u, edge_v), vv = Dot(edge_v, edge_v);
  const double det = uu * vv - uv * uv;
  inv_gram[0] = vv / det;
  inv_gram[1] = -uv / det;
  inv_gram[2] = uu / det;
}

void PatchGeometry::Project(const Vec3& p, double* s, double* t) const {
  const Vec3 d = p - origin;
  const double du = Dot(d, edge_u), dv = Dot(d, edge_v);
  *s = inv_gram[0] * du + inv_gram[1] * dv;
  *t = inv_gram[1] * du + inv_gram[2] * dv;
}

ElementFrame::ElementFrame(const PatchGeometry& g, const Element& e) {
  const double h = std::ldexp(static_cast<double>(e.sign), -e.level);
  origin = g.Point(e.s0, e.t0);
  u = g.edge_u * h;
  v = g.edge_v * h;
  const double scale = std::ldexp(1.0, -e.level);
  area = g.area * scale * scale;
  diameter = g.diameter * scale;
}

double SquaredNorm(const float* v, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i) s += static_cast<double>(v[i]) * v[i];
  return s;
}

Element* NewRoot(const ElementLayout& layout, ElementAllocator& alloc) {
  void* p = alloc.Allocate(layout.stride());
  std::memset(p, 0, layout.stride());
  return new (p) Element();
}

void Subdivide(Element* e, Shape shape, const ElementLayout& layout, ElementAllocator& alloc) {
  HRAD_CHECK(e->IsLeaf());
  HRAD_CHECK_LT(static_cast<int>(e->level), kMaxLevel);
  const size_t stride = layout.stride();
  char* block = static_cast<char*>(alloc.Allocate(kChildren * stride));
  std::memset(block, 0, kChildren * stride);
  const int n = layout.count();
  const Basis& basis = layout.basis();
  const double h = std::ldexp(1.0, -e->level);
  const float* parent_b = layout.B(e);
  const float* parent_u = layout.Unshot(e);
  for (int c = 0; c < kChildren; ++c) {
    Element* child = new (block + c * stride) Element();
    double os, ot, sign;
    Basis::ChildOffset(shape, c, &os, &ot, &sign);
    child->s0 = e->s0 + e->sign * h * os;
    child->t0 = e->t0 + e->sign * h * ot;
    child->level = static_cast<uint8_t>(e->level + 1);
    child->sign = static_cast<int8_t>(e->sign * sign);
    const auto& push = basis.Push(c);
    float* cb = layout.B(child);
    float* cu = layout.Unshot(child);
    for (int ch = 0; ch < kChannels; ++ch) {
      for (int i = 0; i < n; ++i) {
        double b = 0, u = 0;
        for (int j = 0; j < n; ++j) {
          b += push[i][j] * parent_b[ch * n + j];
          u += push[i][j] * parent_u[ch * n + j];
        }
        cb[ch * n + i] = static_cast<float>(b);
        cu[ch * n + i] = static_cast<float>(u);
      }
    }
    child->unshot_energy = static_cast<float>(SquaredNorm(cu, kChannels * n));
  }
  // Published last, with release: CounterpartSubdivided may read it from another thread.
  __atomic_store_n(&e->children, reinterpret_cast<Element*>(block), __ATOMIC_RELEASE);
}

void FreeHierarchy(Element* root, const ElementLayout& layout) {
  if (root == nullptr) return;
  // Iterative post-order over blocks so deep trees cannot overflow the stack.
  std::vector<Element*> stack = {root};
  std::vector<Element*> blocks;
  while (!stack.empty()) {
    Element* e = stack.back();
    stack.pop_back();
    if (e->children == nullptr) continue;
    blocks.push_back(e->children);
    for (int c = 0; c < kChildren; ++c) stack.push_back(layout.Child(e, c));
  }
  for (Element* b : blocks) ElementAllocator::Release(b, kChildren * layout.stride());
  ElementAllocator::Release(root, layout.stride());
}

HierarchyCounts CountHierarchy(const Element* root, const ElementLayout& layout) {
  HierarchyCounts counts;
  std::vector<const Element*> stack = {root};
  while (!stack.empty()) {
    const Element* e = stack.back();
    stack.pop_back();
    ++counts.elements;
    if (e->IsLeaf()) {
      ++counts.leaves;
      continue;
    }
    for (int c = 0; c < kChildren; ++c) stack.push_back(layout.Child(e, c));
  }
  return counts;
}

const Element* FindLeaf(const Element* root, Shape shape, const ElementLayout& layout, double s,
                        double t) {
  const Element* e = root;
  while (!e->IsLeaf()) {
    double es, et;
    PatchToElement(*e, s, t, &es, &et);
    int c;
    if (shape == Shape::kTriangle) {
      // Corner children first; what is left is the middle one.
      if (es + et <= 0.5) c = 0;
      else if (es >= 0.5) c = 1;
      else if (et >= 0.5) c = 2;
      else c = 3;
    } else {
      c = (es >= 0.5 ? 1 : 0) + (et >= 0.5 ? 2 : 0);
    }
    e = layout.Child(e, c);
  }
  return e;
}

}  // namespace hrad

namespace hrad {
namespace {

int ChildContaining(const Element& e, Shape shape, double s, double t) {
  double es, et;
  PatchToElement(e, s, t, &es, &et);
  if (shape == Shape::kTriangle) {
    if (es + et <= 0.5) return 0;
    if (es >= 0.5) return 1;
    if (et >= 0.5) return 2;
    return 3;
  }
  return (es >= 0.5 ? 1 : 0) + (et >= 0.5 ? 2 : 0);
}

// A point well inside e (its centroid), in patch coordinates: it picks the path to e's place
// in another hierarchy of the same patch.
void PointInside(const Element& e, Shape shape, double* s, double* t) {
  const double h = std::ldexp(static_cast<double>(e.sign), -e.level);
  const double c = shape == Shape::kTriangle ? 1.0 / 3 : 0.5;
  *s = e.s0 + h * c;
  *t = e.t0 + h * c;
}

}  // namespace

const Element* FindCounterpart(const Element* root, Shape shape, const ElementLayout& layout,
                               const Element& e) {
  double s, t;  // levels and origins confirm the path
  PointInside(e, shape, &s, &t);
  const Element* x = root;
  while (x->level < e.level) {
    if (x->IsLeaf()) return nullptr;
    x = layout.Child(x, ChildContaining(*x, shape, s, t));
  }
  return x;
}

bool CounterpartSubdivided(const Element* root, Shape shape, const ElementLayout& layout,
                           const Element& e) {
  double s, t;
  PointInside(e, shape, &s, &t);
  const Element* x = root;
  for (;;) {
    const Element* kids = __atomic_load_n(&x->children, __ATOMIC_ACQUIRE);
    if (kids == nullptr) return false;
    if (x->level >= e.level) return true;
    x = reinterpret_cast<const Element*>(reinterpret_cast<const char*>(kids) +
                                         ChildContaining(*x, shape, s, t) * layout.stride());
  }
}

Element* CopyRoot(const Element* source, const ElementLayout& layout, ElementAllocator& alloc) {
  Element* copy = static_cast<Element*>(alloc.Allocate(layout.stride()));
  std::memcpy(static_cast<void*>(copy), source, layout.stride());
  copy->children = nullptr;
  copy->touched = 0;
  return copy;
}

Element* DeepCopyHierarchy(const Element* root, const ElementLayout& layout,
                           ElementAllocator& alloc) {
  Element* copy = CopyRoot(root, layout, alloc);
  if (!root->IsLeaf()) {
    CopyChildren(copy, *root, layout, alloc);
    for (int c = 0; c < kChildren; ++c) {
      Element* child = layout.Child(copy, c);
      const Element* source = layout.Child(root, c);
      if (!source->IsLeaf()) {
        // Recursion depth is bounded by kMaxLevel.
        Element* deep = DeepCopyHierarchy(source, layout, alloc);
        child->children = deep->children;
        deep->children = nullptr;
        ElementAllocator::Release(deep, layout.stride());
      }
    }
  }
  return copy;
}

void CopyChildren(Element* e, const Element& source, const ElementLayout& layout,
                  ElementAllocator& alloc) {
  HRAD_CHECK(e->IsLeaf());
  HRAD_CHECK(!source.IsLeaf());
  const size_t bytes = kChildren * layout.stride();
  char* block = static_cast<char*>(alloc.Allocate(bytes));
  std::memcpy(block, source.children, bytes);
  for (int c = 0; c < kChildren; ++c) {
    Element* child = reinterpret_cast<Element*>(block + c * layout.stride());
    child->children = nullptr;
    child->touched = 0;
  }
  // Published last, with release: CounterpartSubdivided may read it from another thread.
  __atomic_store_n(&e->children, reinterpret_cast<Element*>(block), __ATOMIC_RELEASE);
}

}  // namespace hrad
