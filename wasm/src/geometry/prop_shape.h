// Duet - a prop's shape: its box (geometry/prop_box.h) or, when its file had a mesh, the convex
// hull of that mesh, and the nearest / deepest point of a capsule's axis on it.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The hull comes as planes a . s <= b in the box's fractions s in [0, 1]^3 (Prop::hull, from
// core/scene/prop-shape.js). In the box's frame at its solved edge lengths L_k, x_k = s_k L_k, so
// the plane is sum (a_k / L_k) x_k <= b, made unit: n . x <= h (metres). A prop scaled with a
// character scales its hull with it. Signed distance to the hull: max_j (n_j . x - h_j): inside,
// minus the distance to the nearest face (exact); outside, the Euclidean distance to the hull's
// nearest point (Dykstra's projections on its planes). The point of the hull (the projection on
// the nearest face inside, the nearest point outside) comes as box fractions (a term blends it
// from the 8 corners); its face is the plane farthest from the point.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "geometry/prop_box.h"

namespace duet {

struct PropShape {
  PropBox box;
  std::vector<Eigen::Vector3d> normal;  // the hull's unit outward normals, in the box's axes
  std::vector<double> offset;           // n . x <= offset, x metres from corner 0 in the box's axes
};

// faces 0..5 are the box's (prop_box.h), 6 + j the hull's plane j
PropShape shapeFromCorners(const std::array<Eigen::Vector3d, 8>& corners,
                           const std::vector<std::array<double, 4>>& hull);

BoxPoint nearestShapePoint(const PropShape& shape, const Eigen::Vector3d& p);

Eigen::Vector3d shapeNormal(const PropShape& shape, int face);

// The deepest point of segment [a, b] in the shape, or its nearest outside (samples along the
// segment, then a local refinement): u in [0, 1] and the shape's point there.
SegmentBoxPoint nearestSegmentShapePoint(const PropShape& shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace duet
