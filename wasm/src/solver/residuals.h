// Duet solver - the residuals the objective is made of, with their Jacobians (d residual /
// d positions), as the Gauss-Newton view of the method states them. The local-global solve
// minimises the same sums of squares; these functions evaluate them (per-iteration energy,
// measures) and are what the tests check against finite differences.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

namespace duet {

// Bone length: r = |a - b| - l. J = [n, -n], n = (a - b) / |a - b|.
double boneResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double l, Eigen::Vector3d* ja = nullptr, Eigen::Vector3d* jb = nullptr);

// Contact distance (same form as a bone between two characters): r = |a - b| - d.
inline double contactResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double d, Eigen::Vector3d* ja = nullptr, Eigen::Vector3d* jb = nullptr) {
  return boneResidual(a, b, d, ja, jb);
}

// Capsule separation: r = min(0, |c1 - c2| - s), c1 = a + u (b - a), c2 = c + v (d - c) at the
// closest points (u, v held fixed); J = [(1-u) n, u n, -(1-v) n, -v n] while overlapping.
double capsuleResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                       double u, double v, double s, Eigen::Matrix<double, 3, 4>* J = nullptr);

// Laplacian deformation of one vertex: r = p_j - sum_k w_k p_k - delta (3 values);
// J wrt p_j is I, wrt p_k is -w_k I.
Eigen::Vector3d laplacianResidual(const Eigen::Vector3d& pj, const std::vector<Eigen::Vector3d>& neighbours,
                                  const std::vector<double>& weights, const Eigen::Vector3d& delta);

// Acceleration of the displacement at a triple of frames: r = sum_k a_k (x_k - ref_k) (3 values),
// a = 2/(h1(h1+h2)), -2/(h1 h2), 2/(h2(h1+h2)); J wrt x_k is a_k I.
Eigen::Vector3d accelerationResidual(const Eigen::Vector3d x[3], const Eigen::Vector3d ref[3], double h1, double h2, double a[3] = nullptr);

// Velocity of the displacement between two nodes h frames apart: r = ((x1 - ref1) - (x0 - ref0)) / h
// (3 values); J wrt x0 is -I/h, wrt x1 is I/h.
Eigen::Vector3d velocityResidual(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& ref0,
                                 const Eigen::Vector3d& ref1, double h);

// Balance: r = CoG_xz - CoP (2 values), CoG = sum m_i p_i; J wrt p_i is m_i on x and z.
Eigen::Vector2d balanceResidual(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& mass, const Eigen::Vector2d& cop);

}  // namespace duet
