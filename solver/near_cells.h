// Near-field cells: an element cut into small, roughly square pieces, so that the inner
// integral of a near-singular pair is a sum of exact point-to-polygon form factors, each
// weighted by the polynomial's mean over the piece. Bounded by construction (the weights
// sum to the element's form factor), however close and however elongated the elements are:
// a Gauss rule on a 20:1 strip touching its neighbour is not.
#pragma once

#include "scenes/scene.h"
#include "solver/basis.h"
#include "solver/element.h"

namespace hrad {

struct NearCell {
  Vec3 corners[4];    // counter-clockwise like the element's own
  int n = 0;          // 3 or 4
  double st[4][2]{};  // the corners in element coordinates
};

constexpr int kMaxNearCells = 48;

// Cuts the element of frame `f` into at most kMaxNearCells cells, about `per_side` across
// its shorter side (more along a longer one); returns the count. per_side <= 0: one cell,
// the element itself.
int MakeNearCells(Shape shape, const ElementFrame& f, int per_side, NearCell* cells);

// Mean over the cell of each basis function (exact up to quadratics), so that a polynomial's
// cell means weighted by the cells' areas integrate it exactly over the element.
void CellBasisMeans(const Basis& basis, const NearCell& cell, double* means);

}  // namespace hrad
