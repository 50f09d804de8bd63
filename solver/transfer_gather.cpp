// The quadrature of one link: the incident radiosity's projection onto the receiver's basis,
// by a product Gauss rule in the far field and with the inner integral analytic (Lambert's
// formula over the element or its near cells) in the near field.
#include <algorithm>
#include <cmath>

#include "solver/kernel.h"
#include "solver/near_cells.h"
#include "solver/transfer_kernel.h"

namespace hrad {
namespace {

// A link's power next to a contact (a shared edge, a corner, a gap of an element's size) is
// resolved to this share of itself: one rule's error there has the same sign on every link
// of the same shape along the contact, and those errors add up over a closed scene.
constexpr double kNearShare = 1e-4;
constexpr int kMaxNearDepth = 4;
// A quick link with a large share (PairSamples::large_share): its whole transport is below a
// tenth of the threshold, so only the sum of the rules' errors over many such links matters.
// Two levels to 1e-3 take the energy a closed box 1 x 1 x 3 gains at epsilon 1 (every link
// quick) from 3.4-4.3 % to at most 1.0 % at reflectance 0.95, from 23 % to 1.4 % at 0.99
// (order 1; one level: 1.8 %, 3e-3 or 1e-2 instead of 1e-3: up to 4 %), for 4-6 % more
// time on office-room, the SPLASH room and the Cornell box.
constexpr double kQuickNearShare = 1e-3;
constexpr int kQuickNearDepth = 2;

// The integral over the cell of f (kChannels values at reference point (s, t)) by the rule.
template <typename F>
void RuleOnCell(const RuleTable& t, const QuadCell& c, F& f, double* out) {
  for (int k = 0; k < kChannels; ++k) out[k] = 0;
  for (int p = 0; p < t.n; ++p) {
    const double u = t.points[p].s, v = t.points[p].t;
    double val[kChannels];
    f(c.o[0] + u * c.a[0] + v * c.b[0], c.o[1] + u * c.a[1] + v * c.b[1], val);
    for (int k = 0; k < kChannels; ++k) out[k] += t.points[p].w * c.share * val[k];
  }
}

// Adaptive quadrature: the cell's estimate (`coarse`) against its children's; where they
// disagree by more than tol (summed over channels), each child is refined with half of it.
template <typename F>
void Adaptive(Shape shape, const RuleTable& t, F& f, const QuadCell& c, const double* coarse,
              double tol, int depth, int max_depth, double* out) {
  QuadCell kids[kChildren];
  ChildCells(shape, c, kids);
  double fine[kChildren][kChannels], sum[kChannels] = {0, 0, 0};
  for (int k = 0; k < kChildren; ++k) {
    RuleOnCell(t, kids[k], f, fine[k]);
    for (int ch = 0; ch < kChannels; ++ch) sum[ch] += fine[k][ch];
  }
  double diff = 0;
  for (int ch = 0; ch < kChannels; ++ch) diff += std::fabs(sum[ch] - coarse[ch]);
  if (diff <= tol || depth >= max_depth) {
    for (int ch = 0; ch < kChannels; ++ch) out[ch] += sum[ch];
    return;
  }
  for (int k = 0; k < kChildren; ++k)
    Adaptive(shape, t, f, kids[k], fine[k], 0.5 * tol, depth + 1, max_depth, out);
}

}  // namespace

void ChildCells(Shape shape, const QuadCell& c, QuadCell* kids) {
  const double ha[2] = {0.5 * c.a[0], 0.5 * c.a[1]}, hb[2] = {0.5 * c.b[0], 0.5 * c.b[1]};
  const double q = 0.25 * c.share;
  kids[0] = {{c.o[0], c.o[1]}, {ha[0], ha[1]}, {hb[0], hb[1]}, q};
  kids[1] = {{c.o[0] + ha[0], c.o[1] + ha[1]}, {ha[0], ha[1]}, {hb[0], hb[1]}, q};
  kids[2] = {{c.o[0] + hb[0], c.o[1] + hb[1]}, {ha[0], ha[1]}, {hb[0], hb[1]}, q};
  if (shape == Shape::kTriangle)
    kids[3] = {{c.o[0] + ha[0] + hb[0], c.o[1] + ha[1] + hb[1]}, {-ha[0], -ha[1]}, {-hb[0], -hb[1]}, q};
  else
    kids[3] = {{c.o[0] + ha[0] + hb[0], c.o[1] + ha[1] + hb[1]}, {ha[0], ha[1]}, {hb[0], hb[1]}, q};
}

// Projects the incident radiosity H onto the receiver's basis,
// proj[c][i] = integral over r of phi_i(x) H(x) dx, and adds rho * proj to its gather.
void TransferKernel::Gather(int emitter, PairSamples& ps, const double* given_vis, bool quick) {
  ++ctx_.counters.links;
  const PatchGeometry& ge = *ps.ge;
  const ElementLayout& le = *ps.le;
  const RuleTable& te = *ps.te;
  const int P = ps.P, Q = ps.Q, nr = lr_.count(), ne = le.count();
  const double inv_sqrt_ae = 1.0 / std::sqrt(ps.fe.area);
  const double sqrt_ar = std::sqrt(ps.fr.area), inv_sqrt_ar = 1.0 / sqrt_ar;
  double dbq[kMaxPoints][kChannels];  // emitter unshot radiosity at its nodes
  for (int q = 0; q < Q; ++q)
    for (int c = 0; c < kChannels; ++c) {
      double v = 0;
      for (int j = 0; j < ne; ++j) v += te.psi[q][j] * ps.ue[c * ne + j];
      dbq[q][c] = v * inv_sqrt_ae;
    }
  // A quick link on an emitter element with detail below it (order 1): its light at the
  // nodes, the detail divided by the link's uniform clear share (PairSamples::leafy), so that
  // the clear share, applied to all of it below, leaves the detail unoccluded.
  if (ps.leafy) std::copy(&ps.leafy_db[0][0], &ps.leafy_db[0][0] + Q * kChannels, &dbq[0][0]);
  // Visibility per receiver node: 1 when every sample pair is clear, else the
  // kernel-weighted visible share of the emitter seen from the node, from a denser jittered
  // set of rays (point-sampled visibility is what limits accuracy in penumbrae).
  double vis[kMaxPoints];
  if (given_vis != nullptr)
    std::copy(given_vis, given_vis + P, vis);
  else
    std::fill(vis, vis + P, 1.0);
  // A partial near link integrated over the emitter's nodes needs visibility there.
  const bool partial = given_vis == nullptr && ps.sight == Sight::kPartial;
  const bool emitter_side = ps.near && !ps.outer_on_receiver;
  if (partial && !emitter_side) DenseVisibility(emitter, ps, 0, vis);
  double vis_e[kMaxPoints];
  if (partial && emitter_side) DenseVisibility(emitter, ps, 1, vis_e);
  double proj[kChannels][kMaxBasis] = {};
  // A quick near link on the receiver's nodes takes, at each, the emitter's light weighted by
  // the kernel from it (SeenUnshot): not its plain mean, which is low wherever the node sees
  // the emitter's bright part most, on every such link. By the order, not by whether this
  // shot's light varies, so the rule is one linear map of the emitter's light.
  const bool weighted = quick && ps.near && ps.outer_on_receiver && ne > 1;
  if (!ps.near) {
    // Far field: product Gauss rule.
    for (int p = 0; p < P; ++p) {
      double hp[kChannels] = {0, 0, 0};
      for (int q = 0; q < Q; ++q) {
        const double wg = te.points[q].w * ps.g[p * Q + q];
        for (int c = 0; c < kChannels; ++c) hp[c] += wg * dbq[q][c];
      }
      const double w = vis[p] * tr_.points[p].w * ps.fe.area * sqrt_ar;  // phi = psi/sqrt(A)
      for (int c = 0; c < kChannels; ++c)
        for (int i = 0; i < nr; ++i) proj[c][i] += w * tr_.psi[p][i] * hp[c];
    }
  } else if (ps.outer_on_receiver) {
    ++ctx_.counters.near_links;
    // H(x_p) = vis times the integral over e of G dB: Lambert's formula, exact for the
    // constant basis; a higher-order dB is summed over near cells of e, each the exact form
    // factor of the cell times the mean of dB over it (a Gauss rule for the remainder is
    // unbounded on elongated touching elements).
    NearCell cells[kMaxNearCells];
    double cell_db[kMaxNearCells][kChannels];
    int ncells = 0;
    if (ne > 1 && ps.emitter_varies && !quick) {
      ncells = MakeNearCells(ge.shape, ps.fe, NearCellsPerSide(), cells);
      for (int k = 0; k < ncells; ++k) {
        double psi[kMaxBasis];
        CellBasisMeans(le.basis(), cells[k], psi);
        for (int c = 0; c < kChannels; ++c) {
          double v = 0;
          for (int j = 0; j < ne; ++j) v += psi[j] * ps.ue[c * ne + j];
          cell_db[k][c] = v * inv_sqrt_ae;
        }
      }
    }
    for (int p = 0; p < P; ++p) {
      double hp[kChannels];
      if (weighted) {
        SeenUnshot(ps, &ps.g[p * Q], dbq, hp);
        for (int c = 0; c < kChannels; ++c) hp[c] *= ps.form[0][p];
      } else if (ncells == 0) {  // constant dB over e
        for (int c = 0; c < kChannels; ++c) hp[c] = dbq[0][c] * ps.form[0][p];
      } else {
        std::fill(hp, hp + kChannels, 0.0);
        for (int k = 0; k < ncells; ++k) {
          const double f =
              PointPolygonFormFactor(ps.xs[p], gr_.normal, cells[k].corners, cells[k].n, ge.normal);
          if (f == 0) continue;
          for (int c = 0; c < kChannels; ++c) hp[c] += f * cell_db[k][c];
        }
      }
      const double w = vis[p] * tr_.points[p].w * sqrt_ar;
      for (int c = 0; c < kChannels; ++c)
        for (int i = 0; i < nr; ++i) proj[c][i] += w * tr_.psi[p][i] * hp[c];
    }
  } else {
    ++ctx_.counters.near_links;
    // By symmetry of G: proj_i = integral over e of dB(y) J_i(y) dy with
    // J_i(y) = vis times the integral over r of G phi_i: Lambert's formula for the constant
    // phi_0, near cells of r for the others (as above).
    NearCell cells[kMaxNearCells];
    double cell_psi[kMaxNearCells][kMaxBasis];
    int ncells = 0;
    if (nr > 1) {
      ncells = MakeNearCells(gr_.shape, ps.fr, quick ? 0 : NearCellsPerSide(), cells);
      for (int k = 0; k < ncells; ++k) CellBasisMeans(lr_.basis(), cells[k], cell_psi[k]);
    }
    for (int q = 0; q < Q; ++q) {
      double wg = 0, wgv = 0, vmean = 0;
      for (int p = 0; p < P; ++p) {
        const double k = tr_.points[p].w * ps.g[p * Q + q];
        wg += k;
        wgv += k * vis[p];
        vmean += tr_.points[p].w * vis[p];
      }
      const double vq = partial ? vis_e[q] : wg > 0 ? wgv / wg : vmean;
      double j[kMaxBasis] = {};
      j[0] = ps.form[1][q] * tr_.psi[0][0];  // psi_0 is constant
      if (ncells == 1)                       // quick: the mean of phi
        for (int i = 1; i < nr; ++i) j[i] = ps.form[1][q] * cell_psi[0][i];
      for (int k = 0; k < ncells && ncells > 1; ++k) {
        const double f =
            PointPolygonFormFactor(ps.ys[q], ge.normal, cells[k].corners, cells[k].n, gr_.normal);
        if (f == 0) continue;
        for (int i = 1; i < nr; ++i) j[i] += f * cell_psi[k][i];
      }
      const double w = te.points[q].w * ps.fe.area * vq * inv_sqrt_ar;
      for (int c = 0; c < kChannels; ++c)
        for (int i = 0; i < nr; ++i) proj[c][i] += w * dbq[q][c] * j[i];
    }
  }
  if (ps.near && !partial && !quick) {
    RefineNearPower(ps, vis, {ps.outer_on_receiver, ps.ue, dbq, dbq[0], kNearShare, 0, kMaxNearDepth},
                    proj);
  } else if (ps.near && !partial && ps.large_share) {
    // On the node rule's side: over the receiver the emitter's mean, over the emitter its
    // light. Over the receiver, what varies about the light (its light less the mean) is then
    // integrated over the emitter's own nodes, to the same absolute tolerance: a receiver node
    // next to the contact would weigh the emitter's few nodes by a kernel that peaks between
    // them (SeenUnshot alone: at epsilon 1 the closed box 1 x 1 x 3 of reflectance 0.95 lost
    // 2.1 % at order 3; the mean alone 0.54 %; this 0.000 %). Split by the mean and the rest,
    // not by whether this shot's light varies, the quick link's rule is one linear map of the
    // emitter's light (switching by it put office-room's surfaces 1.3 % apart between two
    // shooting orders on its fixed mesh at epsilon 1).
    double mean[kChannels];
    for (int c = 0; c < kChannels; ++c) mean[c] = te.psi[0][0] * ps.ue[c * ne] * inv_sqrt_ae;
    const double tol = RefineNearPower(
        ps, vis, {ps.outer_on_receiver, ps.ue, dbq, mean, kQuickNearShare, 0, kQuickNearDepth}, proj);
    if (weighted && tol > 0) {
      float ue_rest[kChannels * kMaxBasis];
      std::copy(ps.ue, ps.ue + kChannels * ne, ue_rest);
      double db_rest[kMaxPoints][kChannels];
      for (int c = 0; c < kChannels; ++c) {
        ue_rest[c * ne] = 0;
        for (int q = 0; q < Q; ++q) db_rest[q][c] = dbq[q][c] - mean[c];
      }
      double proj_rest[kChannels][kMaxBasis] = {};
      RefineNearPower(ps, vis, {false, ue_rest, db_rest, nullptr, 0, tol, kQuickNearDepth}, proj_rest);
      for (int c = 0; c < kChannels; ++c) proj[c][0] += proj_rest[c][0];
    }
  }
  // What the blocked rays carry of the emitter's detail (PairSamples::leafy): an unbiased
  // estimate, so it may take a link below nothing where next to no light gets through (the
  // hairline lamp's room, lit only through its gap: the ceiling at -4.5e-5); no link
  // carries less than nothing.
  if (ps.leafy)
    for (int c = 0; c < kChannels; ++c)
      proj[c][0] = std::max(
          0.0, proj[c][0] - ps.fr.area * ps.fe.area * ps.leafy_blocked[c] * inv_sqrt_ar);
  float* gather = lr_.Gather(ps.r);
  for (int c = 0; c < kChannels; ++c) {
    ctx_.incident[c] += proj[c][0] * sqrt_ar;  // phi_0 = 1 / sqrt(A_r)
    if (rho_[c] == 0) continue;
    for (int i = 0; i < nr; ++i) gather[c * nr + i] += static_cast<float>(rho_[c] * proj[c][i]);
  }
  ps.r->touched = 1;
}

}  // namespace hrad

namespace hrad {

void TransferKernel::SeenUnshot(const PairSamples& ps, const double* g,
                                const double (*dbq)[kChannels], double* db) const {
  const RuleTable& te = *ps.te;
  double sw = 0, sum[kChannels] = {0, 0, 0};
  for (int q = 0; q < ps.Q; ++q) {
    const double w = te.points[q].w * g[q];
    sw += w;
    for (int c = 0; c < kChannels; ++c) sum[c] += w * dbq[q][c];
  }
  if (sw > 0) {
    for (int c = 0; c < kChannels; ++c) db[c] = sum[c] / sw;
    return;
  }
  // No node of the emitter is seen from here: its mean.
  const int ne = ps.le->count();
  const double inv_sqrt_ae = 1.0 / std::sqrt(ps.fe.area);
  for (int c = 0; c < kChannels; ++c) db[c] = te.psi[0][0] * ps.ue[c * ne] * inv_sqrt_ae;
}

void TransferKernel::LeafyLight(PairSamples& ps) const {
  const RuleTable& te = *ps.te;
  const int ne = ps.le->count();
  const double inv_sqrt_ae = 1.0 / std::sqrt(ps.fe.area);
  double own[kChannels] = {0, 0, 0}, fine[kChannels] = {0, 0, 0};
  for (int q = 0; q < ps.Q; ++q) {
    EmitterLight(ps, true, te.points[q].s, te.points[q].t, ps.leafy_db[q]);
    for (int c = 0; c < kChannels; ++c) {
      double v = 0;
      for (int j = 0; j < ne; ++j) v += te.psi[q][j] * ps.ue[c * ne + j];
      own[c] += te.points[q].w * v * inv_sqrt_ae;
      fine[c] += te.points[q].w * ps.leafy_db[q][c];
    }
  }
  for (int c = 0; c < kChannels; ++c) {
    ps.leafy_own[c] = own[c];
    ps.leafy_shift[c] = own[c] - fine[c];
    for (int q = 0; q < ps.Q; ++q) ps.leafy_db[q][c] += ps.leafy_shift[c];
  }
  ps.leafy = true;
}

double TransferKernel::RefineNearPower(const PairSamples& ps, const double* vis, const NearPower& np,
                                       double (*proj)[kMaxBasis]) const {
  // Only where visibility is the same for the whole pair: a partial link is refined until
  // its whole transport is below the threshold, and its visibility is known at nodes only.
  for (int p = 1; p < ps.P; ++p)
    if (vis[p] != vis[0]) return 0;
  const double v = vis[0];
  if (v == 0) return 0;
  const double sqrt_ar = std::sqrt(ps.fr.area);
  const QuadCell whole{{0, 0}, {1, 0}, {0, 1}, 1.0};
  double coarse[kChannels], out[kChannels] = {0, 0, 0};
  // The power (W) is `unit` times the integral over the outer side's reference domain.
  const double unit = (np.on_receiver ? ps.fr.area : ps.fe.area) * v * tr_.psi[0][0];
  auto tolerance = [&] {
    if (np.tol > 0) return np.tol;
    double t = 0;
    for (int c = 0; c < kChannels; ++c) t += np.share * std::fabs(coarse[c]) * unit;
    return t;
  };
  if (np.on_receiver) {
    // proj_0 = sqrt(A_r) v dB integral over r of FF(x -> e), dB constant over e (db_const).
    Vec3 corners[4];
    const int nc = ElementCorners(ps.ge->shape, ps.fe, corners);
    auto f = [&](double s, double t, double* val) {
      const double ff =
          PointPolygonFormFactor(ps.fr.Point(s, t), gr_.normal, corners, nc, ps.ge->normal);
      for (int c = 0; c < kChannels; ++c) val[c] = ff * np.db_const[c];
    };
    for (int c = 0; c < kChannels; ++c) {
      coarse[c] = 0;
      for (int p = 0; p < ps.P; ++p) coarse[c] += tr_.points[p].w * ps.form[0][p] * np.db_const[c];
    }
    const double tol = tolerance();
    Adaptive(gr_.shape, tr_, f, whole, coarse, tol / unit, 1, np.max_depth, out);
    for (int c = 0; c < kChannels; ++c) proj[c][0] = sqrt_ar * v * tr_.psi[0][0] * out[c];
    return tol;
  }
  // proj_0 = A_e v / sqrt(A_r) integral over e of dB(y) FF(y -> r), dB = the polynomial ue.
  Vec3 corners[4];
  const int nc = ElementCorners(gr_.shape, ps.fr, corners);
  const int ne = ps.le->count();
  const double inv_sqrt_ae = 1.0 / std::sqrt(ps.fe.area);
  auto f = [&](double s, double t, double* val) {
    const double ff =
        PointPolygonFormFactor(ps.fe.Point(s, t), ps.ge->normal, corners, nc, gr_.normal);
    double psi[kMaxBasis];
    ps.le->basis().Evaluate(s, t, psi);
    for (int c = 0; c < kChannels; ++c) {
      double db = 0;
      for (int j = 0; j < ne; ++j) db += psi[j] * np.ue[c * ne + j];
      val[c] = ff * db * inv_sqrt_ae;
    }
  };
  for (int c = 0; c < kChannels; ++c) {
    coarse[c] = 0;
    for (int q = 0; q < ps.Q; ++q) coarse[c] += ps.te->points[q].w * ps.form[1][q] * np.dbq[q][c];
  }
  const double tol = tolerance();
  Adaptive(ps.ge->shape, *ps.te, f, whole, coarse, tol / unit, 1, np.max_depth, out);
  for (int c = 0; c < kChannels; ++c) proj[c][0] = ps.fe.area * v / sqrt_ar * tr_.psi[0][0] * out[c];
  return tol;
}

}  // namespace hrad
