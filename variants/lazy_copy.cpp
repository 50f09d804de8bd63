// Emitter copies.
#include "variants/lazy_copy.h"

namespace hrad {

Element* EmitterCopy::For(int patch, int64_t shot, const Element* source, TransferContext& ctx,
                          CopyStats& stats) {
  if (shot != shot_ || patch != patch_) {
    const PhaseScope phase(Phase::kCopy);
    Reset();
    patch_ = patch;
    shot_ = shot;
    const ElementLayout& l = core_.layout(patch);
    ++stats.copies;
    if (lazy_) {
      root_ = CopyRoot(source, l, *ctx.allocator);
    } else {
      root_ = DeepCopyHierarchy(source, l, *ctx.allocator);
      stats.elements_copied += CountHierarchy(root_, l).elements - 1;
    }
  }
  ctx.emitter_source = lazy_ ? source : nullptr;
  return root_;
}

void EmitterCopy::MakeIndependent(const Element* source, TransferContext& ctx,
                                  CopyStats& stats) {
  const PhaseScope phase(Phase::kCopy);
  const int patch = patch_;
  const int64_t shot = shot_;
  const ElementLayout& l = core_.layout(patch);
  Reset();
  patch_ = patch;
  shot_ = shot;
  root_ = DeepCopyHierarchy(source, l, *ctx.allocator);
  stats.elements_copied += CountHierarchy(root_, l).elements - 1;
  ctx.emitter_source = nullptr;
}

void EmitterCopy::Reset() {
  const PhaseScope phase(Phase::kCopy);
  if (root_ != nullptr) FreeHierarchy(root_, core_.layout(patch_));
  root_ = nullptr;
  patch_ = -1;
  shot_ = -1;
}

}  // namespace hrad
