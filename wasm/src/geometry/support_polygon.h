// Duet - support polygon on the ground plane.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// supportPolygon(pts): the convex hull of 2D points (ground-plane coordinates of the planted
// foot contacts), counter-clockwise, starting at the lexicographically smallest point. It is
// computed by the duet-spade Rust crate (wasm/spade) from spade's Delaunay triangulation:
// exact duplicates collapse, collinear points on an edge are not vertices, non-finite points
// are ignored. Degenerate results: {} for no point, {p} for one distinct point, {a, b} (the
// extreme points) when all points are collinear.
//
// closestPointInPolygon(poly, q): the point of the convex polygon `poly` (as returned by
// supportPolygon: CCW, convex) nearest to q; q itself when q is inside or on the boundary.
// For a 1-point polygon that point, for a 2-point polygon the nearest point of the segment,
// for an empty polygon q itself (no constraint).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" {
// Implemented in Rust (wasm/spade/src/lib.rs); see that file for the contract.
size_t duet_convex_hull_2d(const double* xy, size_t n, uint32_t* out_idx, size_t cap);
const char* duet_spade_version(void);
}

namespace duet {

// Hull vertex indices into pts (CCW, first = lexicographically smallest).
std::vector<int> convexHullIndices2d(const std::vector<Eigen::Vector2d>& pts);

std::vector<Eigen::Vector2d> supportPolygon(const std::vector<Eigen::Vector2d>& pts);

Eigen::Vector2d closestPointInPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q);

}  // namespace duet
