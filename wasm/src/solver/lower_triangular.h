// Duet solver - the inverse and the Gramian of a lower-triangular matrix, each in n^3 / 3 flops.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A general triangular solve with an n x n right-hand side costs n^3 flops, a rank-n update n^3;
// when the right-hand side is (a selection of) the identity, its zeros make two thirds of that
// work vanish. Both functions recurse on halves, L = [L11 0; L21 L22], so that the bulk of the
// flops runs in Eigen's blocked triangular products:
//   inverse:  M = L^-1 = [M11 0; -M22 L21 M11  M22],  M11 = L11^-1, M22 = L22^-1;
//   Gramian:  G = M^T M = [M11^T M11 + M21^T M21  .; M22^T M21  M22^T M22]  (lower triangle).
// Units: those of the entries (L^-1 has their inverse, M^T M their square).
#pragma once

#include <Eigen/Core>

namespace duet {

// M = L^-1 for lower-triangular L (only L's lower triangle is read); M's strict upper triangle
// is set to zero. L's diagonal must be nonzero (a Cholesky factor's is positive). scratch: the
// caller's working matrix (this file is built without exception handling in WASM, as
// block_banded.h says, and keeps nothing of its own).
void lowerTriangularInverse(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> M,
                            Eigen::MatrixXd& scratch);

// The lower triangle of G = M^T M for lower-triangular M (only M's lower triangle is read); G's
// strict upper triangle is left as it was.
void lowerGramian(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Ref<Eigen::MatrixXd> G);

}  // namespace duet
