// The refinement oracle's measures: what the bases cannot represent of a pair's transport
// (kernel residuals, near-field form factors), and what an emitter element misplaces by
// shooting its own polynomial instead of its subtree.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/kernel.h"
#include "solver/transfer_kernel.h"

namespace hrad {

void TransferKernel::SampleNearSide(PairSamples& ps, int side, bool tests) const {
  static constexpr double kSquareTests[PairSamples::kTests][2] = {
      {0.1, 0.1}, {0.9, 0.1}, {0.9, 0.9}, {0.1, 0.9}, {0.5, 0.5}};
  static constexpr double kTriangleTests[PairSamples::kTests][2] = {
      {0.08, 0.08}, {0.84, 0.08}, {0.08, 0.84}, {0.45, 0.1}, {0.1, 0.45}};
  const PatchGeometry& here = side == 0 ? gr_ : *ps.ge;
  const PatchGeometry& there = side == 0 ? *ps.ge : gr_;
  const ElementFrame& fh = side == 0 ? ps.fr : ps.fe;
  const ElementFrame& ft = side == 0 ? ps.fe : ps.fr;
  Vec3 corners[4];
  const int nc = ElementCorners(there.shape, ft, corners);
  if (!ps.side_sampled[side]) {
    const Vec3* nodes = side == 0 ? ps.xs : ps.ys;
    const int n = side == 0 ? ps.P : ps.Q;
    for (int k = 0; k < n; ++k) {
      ps.form[side][k] = PointPolygonFormFactor(nodes[k], here.normal, corners, nc, there.normal);
      ps.side_fmax[side] = std::max(ps.side_fmax[side], ps.form[side][k]);
    }
    ps.fmax = std::max(ps.fmax, ps.side_fmax[side]);
    ps.side_sampled[side] = true;
  }
  if (!tests || ps.tests_sampled[side]) return;
  const Basis& basis = (side == 0 ? lr_ : *ps.le).basis();
  const auto& points = here.shape == Shape::kTriangle ? kTriangleTests : kSquareTests;
  for (int k = 0; k < PairSamples::kTests; ++k) {
    const Vec3 x = fh.Point(points[k][0], points[k][1]);
    ps.form_test[side][k] = PointPolygonFormFactor(x, here.normal, corners, nc, there.normal);
    ps.fmax = std::max(ps.fmax, ps.form_test[side][k]);
    basis.Evaluate(points[k][0], points[k][1], ps.test_psi[side][k]);
  }
  ps.tests_sampled[side] = true;
}

double TransferKernel::Residual(const RuleTable& t, int count, const double* f, int stride) {
  double c[kMaxBasis], worst = 0;
  for (int i = 0; i < count; ++i) {
    c[i] = 0;
    for (int k = 0; k < t.n; ++k) c[i] += t.points[k].w * t.psi[k][i] * f[k * stride];
  }
  for (int k = 0; k < t.n; ++k) {
    double fit = 0;
    for (int i = 0; i < count; ++i) fit += c[i] * t.psi[k][i];
    worst = std::max(worst, std::fabs(f[k * stride] - fit));
  }
  return worst;
}

double TransferKernel::EmitterDetailNorm(const PairSamples& ps) const {
  const double own = SquaredNorm(ps.ue, kChannels * ps.le->count());
  const double missing = ps.e->unshot_energy - own;
  // Below float rounding of the stored energy there is nothing below this element.
  return missing > 1e-5 * own ? std::sqrt(missing) : 0.0;
}

double TransferKernel::EmitterDetail(PairSamples& ps, bool with_visibility) {
  const double norm = EmitterDetailNorm(ps);
  if (norm == 0) return 0;
  // F(y), the receiver element's form factor seen from emitter point y, at the emitter's
  // nodes: analytic in the near field, the product rule's inner sum in the far field.
  const int Q = ps.Q, ne = ps.le->count();
  double f[kMaxPoints] = {};
  if (ps.near) {
    SampleNearSide(ps, 1, /*tests=*/true);
    std::copy(ps.form[1], ps.form[1] + Q, f);
  } else {
    for (int q = 0; q < Q; ++q) {
      double v = 0;
      for (int p = 0; p < ps.P; ++p) v += tr_.points[p].w * ps.g[p * Q + q];
      f[q] = v * ps.fr.area;
    }
  }
  // With visibility (a partial pair), F V: where the emitter's light is and where it is
  // hidden are not independent, and V can vary across the element far more than F.
  if (with_visibility)
    for (int q = 0; q < Q; ++q) f[q] *= NodeVisibility(ps, 1, q);
  double worst = Residual(*ps.te, ne, f, 1);
  if (ps.near && !with_visibility) {
    // The test points see what symmetric nodes hide (a form factor peaked at a shared edge).
    double c[kMaxBasis];
    for (int i = 0; i < ne; ++i) {
      c[i] = 0;
      for (int q = 0; q < Q; ++q) c[i] += ps.te->points[q].w * ps.te->psi[q][i] * f[q];
    }
    for (int k = 0; k < PairSamples::kTests; ++k) {
      double fit = 0;
      for (int i = 0; i < ne; ++i) fit += c[i] * ps.test_psi[1][k][i];
      worst = std::max(worst, std::fabs(ps.form_test[1][k] - fit));
    }
  }
  if (ps.near) {
    // Nodes and test points miss a receiver much smaller than the emitter and close to it:
    // its form factor is a spike between them (a ceiling tile seen from the wall below it,
    // the wall lit at its top by the tile's neighbour). There, bound |F - P F| by F's
    // largest possible value, A_r / (pi d^2) at the elements' least distance d, at most 1.
    const double d = LeastDistance(ps);
    const double cap = d > 0 ? std::min(1.0, ps.fr.area / (std::numbers::pi * d * d)) : 1.0;
    worst = std::max(worst, cap);
  }
  // || F - P F ||_L2(e) <= sqrt(A_e) max |F - P F|, estimated at the samples.
  return MaxComponent(rho_) * norm * std::sqrt(ps.fe.area) * worst;
}

TransferKernel::Variation TransferKernel::OracleVariation(PairSamples& ps,
                                                          bool with_visibility) const {
  const int P = ps.P, Q = ps.Q, nr = lr_.count(), ne = ps.le->count();
  Variation v;
  if (ps.near) {
    // Per side, the residual of the form factor to the other element across its nodes and
    // test points, in kernel units (per unit area of the other element): on the receiver it
    // measures how well the basis represents what arrives, on the emitter (when it carries
    // the outer integral) the quadrature error. With visibility, nodes only: it is known
    // there only.
    for (int side = 0; side < 2; ++side) {
      if (side == 1 && ps.outer_on_receiver) break;
      if (!with_visibility) SampleNearSide(ps, side, /*tests=*/true);
      const RuleTable& t = side == 0 ? tr_ : *ps.te;
      const int count = side == 0 ? nr : ne;
      const int n = side == 0 ? P : Q;
      const double other_area = side == 0 ? ps.fe.area : ps.fr.area;
      double fv[kMaxPoints], c[kMaxBasis], mean = 0;
      for (int k = 0; k < n; ++k) {
        fv[k] = ps.form[side][k] * (with_visibility ? NodeVisibility(ps, side, k) : 1.0);
        mean += t.points[k].w * fv[k];
      }
      double worst;
      if (!kernel_oracle_) {
        worst = 0.5 * (with_visibility ? ps.fmax : mean);
      } else {
        for (int i = 0; i < count; ++i) {
          c[i] = 0;
          for (int k = 0; k < n; ++k) c[i] += t.points[k].w * t.psi[k][i] * fv[k];
        }
        worst = Residual(t, count, fv, 1);
        if (!with_visibility)
          for (int k = 0; k < PairSamples::kTests; ++k) {
            double fit = 0;
            for (int i = 0; i < count; ++i) fit += c[i] * ps.test_psi[side][k][i];
            worst = std::max(worst, std::fabs(ps.form_test[side][k] - fit));
          }
      }
      (side == 0 ? v.receiver : v.emitter) = worst / other_area;
    }
    if (!kernel_oracle_ && ps.outer_on_receiver) v.emitter = v.receiver;
    return v;
  }
  double gv[kMaxPoints * kMaxPoints];
  for (int i = 0; i < P * Q; ++i) gv[i] = with_visibility && ps.blocked[i] ? 0.0 : ps.g[i];
  if (!kernel_oracle_) {
    // Hanrahan's criterion, the transported power rho F dB A, split by area; with a shadow
    // boundary between the samples, the whole unoccluded transport is uncertain.
    double mean = 0;
    for (int p = 0; p < P; ++p)
      for (int q = 0; q < Q; ++q) mean += tr_.points[p].w * ps.te->points[q].w * gv[p * Q + q];
    v.receiver = v.emitter = 0.5 * (with_visibility ? ps.gmax : mean);
    return v;
  }
  // Kernel variation: the residual of G V after projecting it, along each side, onto that
  // side's basis (the constant at order 1, the linear polynomials at order 2, ...).
  for (int q = 0; q < Q; ++q) v.receiver = std::max(v.receiver, Residual(tr_, nr, gv + q, Q));
  for (int p = 0; p < P; ++p) v.emitter = std::max(v.emitter, Residual(*ps.te, ne, gv + p * Q, 1));
  return v;
}

}  // namespace hrad
