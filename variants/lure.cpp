// Lure creation and merging.
#include "variants/lure.h"

#include <cmath>
#include <vector>

#include "solver/sync.h"

namespace hrad {
namespace {

// Simultaneous descent of receiver and lure; returns true if anything was added below.
bool MergeInto(Element* dst, Element* src, Shape shape, const ElementLayout& l,
               ElementAllocator& alloc) {
  bool any = false;
  float* dg = l.Gather(dst);
  const float* sg = l.Gather(src);
  for (int i = 0; i < kChannels * l.count(); ++i) {
    dg[i] += sg[i];
    any |= sg[i] != 0;
  }
  if (!src->IsLeaf()) {
    if (dst->IsLeaf()) Subdivide(dst, shape, l, alloc);
    for (int c = 0; c < kChildren; ++c) any |= MergeInto(l.Child(dst, c), l.Child(src, c), shape, l, alloc);
  }
  if (any) dst->touched = 1;
  return any;
}

}  // namespace

double LurePower(const Solver& core, const Lure& lure) {
  const PhaseScope phase(Phase::kLureMerge);
  const ElementLayout& l = core.layout(lure.patch);
  const PatchGeometry& g = core.geometry(lure.patch);
  double power = 0;
  std::vector<const Element*> stack = {lure.root};
  while (!stack.empty()) {
    const Element* e = stack.back();
    stack.pop_back();
    const float* gather = l.Gather(const_cast<Element*>(e));
    const double sqrt_a = std::sqrt(ElementFrame(g, *e).area);
    for (int c = 0; c < kChannels; ++c) power += gather[c * l.count()] * sqrt_a / kChannels;
    if (!e->IsLeaf())
      for (int c = 0; c < kChildren; ++c) stack.push_back(l.Child(e, c));
  }
  return power;
}

Lure MakeLure(const Solver& core, int patch, ElementAllocator& alloc) {
  Lure lure;
  lure.patch = patch;
  lure.root = NewRoot(core.layout(patch), alloc);
  return lure;
}

void MergeLure(Solver& core, Lure& lure, ElementAllocator& alloc) {
  const PhaseScope phase(Phase::kLureMerge);
  const ElementLayout& l = core.layout(lure.patch);
  MergeInto(core.root(lure.patch), lure.root, core.geometry(lure.patch).shape, l, alloc);
  core.RecordIncident(lure.patch, lure.incident);
  FreeHierarchy(lure.root, l);
  lure.root = nullptr;
}

}  // namespace hrad
