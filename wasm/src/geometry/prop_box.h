// Duet - a prop's box, made from its 8 corner points (Prop, solver/types.h: corner k at +x if
// bit 0 of k, +y if bit 1, +z if bit 2), and the signed distance of a point to it.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The box's frame: origin corner 0, edges e_k = corner(1 << k) - corner 0 (k = x, y, z). A point
// of the box is the trilinear blend of the corners at its fractions (s_x, s_y, s_z) in [0, 1]^3,
// which is linear in the corners: a term can hold a point of the box as sum w_c corner_c.
// Signed distance (metres): outside, the distance to the nearest point of the box; inside, minus
// the distance to the nearest face. The face is the one that point lies on (outside: the axis of
// the largest excess), its outward normal the box's normal there.
#pragma once

#include <array>

#include <Eigen/Core>

namespace duet {

struct PropBox {
  Eigen::Vector3d origin;
  std::array<Eigen::Vector3d, 3> axis;  // unit edge directions
  std::array<double, 3> length;         // edge lengths, metres
};

struct BoxPoint {
  double distance = 0;               // signed, metres
  std::array<double, 3> fraction{};  // the nearest point of the box's surface, as s_x, s_y, s_z
  int face = 0;                      // axis * 2 + (1 on the + side)
};

PropBox boxFromCorners(const std::array<Eigen::Vector3d, 8>& corners);

BoxPoint nearestBoxPoint(const PropBox& box, const Eigen::Vector3d& p);

// The trilinear weight of each corner at the fractions.
std::array<double, 8> cornerWeights(const std::array<double, 3>& fraction);

Eigen::Vector3d outwardNormal(const PropBox& box, int face);

// A point of a capsule's axis (u in [0, 1] from a to b) and the prop's point nearest it
// (geometry/prop_shape.h nearestSegmentShapePoint).
struct SegmentBoxPoint {
  double u = 0;
  BoxPoint box;
};

}  // namespace duet
