// Duet - interaction mesh (Delaunay tetrahedralization of the scene's vertices).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// What it computes
// ----------------
// interactionMeshEdges(xyz, n) returns the edges of the Delaunay tetrahedralization of the n
// points xyz[3i..3i+2] (CGAL Delaunay_triangulation_3 over the Exact_predicates_inexact_
// constructions kernel, so the combinatorics are exact for the given doubles). Each edge is
// a pair (i, j) of input indices with i < j; the list is sorted lexicographically and has no
// repeats. This is the "interaction mesh" of Ho, Komura and Tai (2010): the graph whose
// Laplacian coordinates the retargeting solver preserves.
//
// Conventions for inputs that are not in general position
// -------------------------------------------------------
// - Exact duplicates (bitwise-equal coordinates): only the lowest index of each group of equal
//   points (its "representative") goes into the triangulation. Every other member of the group
//   is connected to its representative by one edge (rep, dup) and gets no other edge. This keeps
//   the graph connected and makes the solver hold coincident points together, without giving
//   duplicates the representative's whole neighbourhood (which would weigh that region twice).
// - Fewer than 4 affinely independent points: CGAL's triangulation then has dimension 2, 1 or
//   0, and the edges are those of the lower-dimensional Delaunay triangulation: the 2D Delaunay
//   triangulation of coplanar points (for cocircular sets CGAL's symbolic perturbation picks the
//   diagonals), the chain of consecutive points along the line for collinear points, nothing
//   for a single point. Duplicates are handled as above in every dimension.
// - Cospherical points in 3D: the Delaunay tetrahedralization is not unique; CGAL's symbolic
//   perturbation (by lexicographic order of the points) picks one, independent of input order.
// - Non-finite coordinates: std::invalid_argument.
//
// The result is deterministic: it depends only on the set of points (and, for duplicates, on
// which index is lowest), not on their order, the thread or the platform (native or WASM).
#pragma once

#include <array>
#include <utility>
#include <vector>

namespace duet {

// Edges (i<j, sorted, unique) of the Delaunay tetrahedralization of the n points xyz[3*n].
std::vector<std::pair<int, int>> interactionMeshEdges(const double* xyz, int n);

// The finite cells (tetrahedra) of the same triangulation, as 4 input indices each (sorted
// ascending within a cell, cells sorted). Empty when the points do not span 3D. Duplicates do
// not appear (only representatives). For tests and for the solver's volume terms.
std::vector<std::array<int, 4>> delaunayTetrahedra(const double* xyz, int n);

}  // namespace duet
