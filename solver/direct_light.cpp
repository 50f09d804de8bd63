// Direct light: an isotropic point light projected onto a receiver's hierarchy, refined by
// the same oracle, with shadow rays to the light.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/kernel.h"
#include "solver/transfer_kernel.h"

namespace hrad {

bool TransferKernel::RefineDirect(const PointLight& light, Element* r) {
  ++ctx_.counters.element_pairs;
  const ElementFrame fr(gr_, *r);
  const int P = tr_.n, nr = lr_.count();
  Vec3 xs[kMaxPoints];
  double g[kMaxPoints];  // cos(theta) / d^2 at the nodes
  double gmax_u = 0;
  for (int p = 0; p < P; ++p) {
    xs[p] = fr.Point(tr_.points[p].s, tr_.points[p].t);
    const Vec3 d = light.position - xs[p];
    const double c = Dot(gr_.normal, d);
    double d2 = Dot(d, d);
    if (d2 < s_.r2_min_) d2 = s_.r2_min_;
    g[p] = c > 0 ? c / (d2 * std::sqrt(d2)) : 0.0;
    gmax_u = std::max(gmax_u, g[p]);
  }
  double scale = 0;  // largest reflected intensity, W/sr (0 for a black receiver: accepted)
  for (int c = 0; c < kChannels; ++c)
    scale = std::max(scale, rho_[c] * light.power[c] / (4 * std::numbers::pi));
  const bool can_split = CanSplit(*r, fr.area);
  if (gmax_u == 0) {
    // The light may still see part of the element (it straddles the light's horizon).
    Vec3 corners[4];
    const int n = ElementCorners(gr_.shape, fr, corners);
    bool any_front = false;
    for (int i = 0; i < n; ++i) any_front |= Dot(gr_.normal, light.position - corners[i]) > 0;
    if (!any_front || !can_split) return false;
  }
  uint8_t blocked[kMaxPoints] = {};
  bool partial = false;
  if (s_.effects_.visibility && gmax_u > 0) {
    Segment segs[kMaxPoints];
    int idx[kMaxPoints], m = 0;
    for (int p = 0; p < P; ++p)
      if (g[p] > 0) segs[m] = {xs[p], light.position}, idx[m++] = p;
    uint8_t hit[kMaxPoints];
    s_.visibility_->Occluded(std::span<const Segment>(segs, m), receiver_, receiver_, hit);
    ctx_.counters.rays += m;
    int nblocked = 0;
    for (int k = 0; k < m; ++k)
      if (hit[k]) blocked[idx[k]] = 1, ++nblocked;
    if (nblocked == m) return false;
    partial = nblocked > 0;
  }
  double gv[kMaxPoints], gmean = 0, gsum_u = 0;
  for (int p = 0; p < P; ++p) {
    gv[p] = blocked[p] ? 0.0 : g[p];
    gmean += tr_.points[p].w * gv[p];
    gsum_u += tr_.points[p].w * g[p];
  }
  double measure;
  if (kernel_oracle_)
    measure = std::max(Residual(tr_, nr, gv, 1), partial ? Residual(tr_, nr, g, 1) : 0.0);
  else
    measure = partial ? gmax_u : gmean;
  const double err = scale * fr.area * measure;
  if ((err > threshold_ || gmax_u == 0) && can_split) {
    EnsureChildren(r, gr_, lr_);
    bool any = false;
    for (int c = 0; c < kChildren; ++c) any |= RefineDirect(light, lr_.Child(r, c));
    if (any) r->touched = 1;
    return any;
  }
  ++ctx_.counters.links;
  // The mean is exact by the element's solid angle (integral of cos/d^2 dA), scaled by the
  // visible fraction; higher moments by quadrature.
  Vec3 corners[4];
  const int n = ElementCorners(gr_.shape, fr, corners);
  const double visible = gsum_u > 0 ? gmean / gsum_u : 0.0;
  const double integral = PolygonSolidAngle(light.position, corners, n) * visible;  // of cos/d^2
  float* gather = lr_.Gather(r);
  const double sqrt_ar = std::sqrt(fr.area);
  for (int c = 0; c < kChannels; ++c) {
    const double intensity = light.power[c] / (4 * std::numbers::pi);
    ctx_.incident[c] += intensity * integral;
    gather[c * nr] += static_cast<float>(rho_[c] * intensity * integral / sqrt_ar);
    for (int i = 1; i < nr; ++i) {
      double v = 0;
      for (int p = 0; p < P; ++p) v += tr_.points[p].w * tr_.psi[p][i] * (blocked[p] ? 0 : g[p]);
      gather[c * nr + i] += static_cast<float>(rho_[c] * intensity * sqrt_ar * v);
    }
  }
  r->touched = 1;
  return true;
}

void Solver::GatherDirectLight(const PointLight& light, int patch, TransferContext& ctx) {
  ctx.incident = {0, 0, 0};
  TransferKernel kernel(*this, patch, ctx);
  if (kernel.RefineDirect(light, roots_[patch])) roots_[patch]->touched = 1;
}

}  // namespace hrad
