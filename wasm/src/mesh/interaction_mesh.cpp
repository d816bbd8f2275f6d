// Duet - interaction mesh. See interaction_mesh.h for what is computed.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/interaction_mesh.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/hilbert_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace duet {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;

struct Prepared {
  std::vector<int> rep;   // rep[i] = representative (lowest index) of point i's duplicate group
  std::vector<int> reps;  // the representatives, ascending
};

Prepared prepare(const double* xyz, int n) {
  if (n < 0 || (n > 0 && xyz == nullptr)) throw std::invalid_argument("interaction mesh: bad input");
  for (int i = 0; i < 3 * n; ++i)
    if (!std::isfinite(xyz[i])) throw std::invalid_argument("interaction mesh: non-finite coordinate");
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto lex = [xyz](int a, int b) {
    const double* p = xyz + 3 * a;
    const double* q = xyz + 3 * b;
    if (p[0] != q[0]) return p[0] < q[0];
    if (p[1] != q[1]) return p[1] < q[1];
    if (p[2] != q[2]) return p[2] < q[2];
    return a < b;
  };
  std::sort(order.begin(), order.end(), lex);
  Prepared out;
  out.rep.assign(n, -1);
  for (int k = 0; k < n;) {
    int m = k + 1;
    const double* p = xyz + 3 * order[k];
    while (m < n) {
      const double* q = xyz + 3 * order[m];
      if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2]) break;
      ++m;
    }
    // order[k] is the lowest index of the group (ties sorted by index)
    for (int t = k; t < m; ++t) out.rep[order[t]] = order[k];
    out.reps.push_back(order[k]);
    k = m;
  }
  std::sort(out.reps.begin(), out.reps.end());
  return out;
}

void triangulate(const double* xyz, const Prepared& pr, Delaunay& dt) {
  std::vector<std::pair<Point, int>> pts;
  pts.reserve(pr.reps.size());
  for (int i : pr.reps) pts.emplace_back(Point(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]), i);
  // A deterministic spatial order (no random shuffle), then incremental insertion with the
  // previous vertex as the location hint. For the Delaunay triangulation the result does not
  // depend on this order; it only makes the insertion fast.
  using Traits = CGAL::Spatial_sort_traits_adapter_3<K, CGAL::First_of_pair_property_map<std::pair<Point, int>>>;
  CGAL::hilbert_sort(pts.begin(), pts.end(), Traits());
  Delaunay::Vertex_handle hint;
  for (const auto& [p, idx] : pts) {
    Delaunay::Vertex_handle v = (hint == Delaunay::Vertex_handle()) ? dt.insert(p) : dt.insert(p, hint);
    v->info() = idx;
    hint = v;
  }
}

}  // namespace

std::vector<std::pair<int, int>> interactionMeshEdges(const double* xyz, int n) {
  Prepared pr = prepare(xyz, n);
  std::vector<std::pair<int, int>> edges;
  if (pr.reps.size() >= 2) {
    Delaunay dt;
    triangulate(xyz, pr, dt);
    edges.reserve(dt.number_of_finite_edges() + (n - pr.reps.size()));
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
      int a = e->first->vertex(e->second)->info();
      int b = e->first->vertex(e->third)->info();
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  for (int i = 0; i < n; ++i)
    if (pr.rep[i] != i) edges.emplace_back(pr.rep[i], i);  // rep < i by construction
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

std::vector<std::array<int, 4>> delaunayTetrahedra(const double* xyz, int n) {
  Prepared pr = prepare(xyz, n);
  std::vector<std::array<int, 4>> cells;
  if (pr.reps.size() < 4) return cells;
  Delaunay dt;
  triangulate(xyz, pr, dt);
  if (dt.dimension() < 3) return cells;
  cells.reserve(dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
    std::array<int, 4> t{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()};
    std::sort(t.begin(), t.end());
    cells.push_back(t);
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

}  // namespace duet
