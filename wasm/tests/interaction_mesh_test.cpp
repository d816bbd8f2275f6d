// Tests of the interaction mesh (wasm/src/mesh/interaction_mesh.h).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The independent check: for points in general position the Delaunay tetrahedralization is
// unique, and a 4-subset is one of its cells iff no other point lies inside or on its
// circumsphere. The brute-force reference enumerates all 4-subsets with plain long double
// arithmetic (no CGAL) and keeps those with an empty circumsphere by a clear margin; random
// points make ties vanishingly unlikely, and subsets near a tie fail the test loudly instead
// of passing by chance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "mesh/interaction_mesh.h"

using duet::delaunayTetrahedra;
using duet::interactionMeshEdges;
using Edges = std::vector<std::pair<int, int>>;

namespace {

using LD = long double;

std::vector<double> randomPoints(int n, unsigned seed, double scale = 1.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> p(3 * n);
  for (double& x : p) x = u(rng);
  return p;
}

LD det3(LD a, LD b, LD c, LD d, LD e, LD f, LD g, LD h, LD i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

// orientation of (a,b,c,d): > 0 if d is on the positive side
LD orient(const double* a, const double* b, const double* c, const double* d) {
  return det3(LD(b[0]) - a[0], LD(b[1]) - a[1], LD(b[2]) - a[2], LD(c[0]) - a[0], LD(c[1]) - a[1], LD(c[2]) - a[2],
              LD(d[0]) - a[0], LD(d[1]) - a[1], LD(d[2]) - a[2]);
}

// > 0 if e is inside the circumsphere of the (positively oriented) tetrahedron abcd.
LD insphere(const double* a, const double* b, const double* c, const double* d, const double* e) {
  auto row = [e](const double* p, LD* r) {
    r[0] = LD(p[0]) - e[0];
    r[1] = LD(p[1]) - e[1];
    r[2] = LD(p[2]) - e[2];
    r[3] = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  };
  LD m[4][4];
  row(a, m[0]);
  row(b, m[1]);
  row(c, m[2]);
  row(d, m[3]);
  // 4x4 determinant by cofactor expansion along the last column
  LD det = 0;
  for (int r = 0; r < 4; ++r) {
    LD s[3][3];
    for (int i = 0, k = 0; i < 4; ++i) {
      if (i == r) continue;
      for (int j = 0; j < 3; ++j) s[k][j] = m[i][j];
      ++k;
    }
    LD minor = det3(s[0][0], s[0][1], s[0][2], s[1][0], s[1][1], s[1][2], s[2][0], s[2][1], s[2][2]);
    det += ((r + 3) % 2 == 0 ? 1 : -1) * m[r][3] * minor;
  }
  // sign convention: for positively oriented abcd, det < 0 means e inside; flip to "> 0 inside"
  return -det;
}

// Signed "e inside circumsphere of abcd", normalised so that > 0 means inside regardless of
// the orientation of abcd.
LD insideSphere(const std::vector<double>& p, const std::array<int, 4>& t, int e) {
  const double* a = &p[3 * t[0]];
  const double* b = &p[3 * t[1]];
  const double* c = &p[3 * t[2]];
  const double* d = &p[3 * t[3]];
  LD o = orient(a, b, c, d);
  LD s = insphere(a, b, c, d, &p[3 * e]);
  return o > 0 ? s : -s;
}

std::vector<std::array<int, 4>> bruteForceDelaunay(const std::vector<double>& p, int n, int* nearTies) {
  std::vector<std::array<int, 4>> cells;
  *nearTies = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c)
        for (int d = c + 1; d < n; ++d) {
          std::array<int, 4> t{a, b, c, d};
          if (std::fabs(orient(&p[3 * a], &p[3 * b], &p[3 * c], &p[3 * d])) < 1e-12L) continue;
          bool empty = true;
          LD closest = 1e300L;
          for (int e = 0; e < n && empty; ++e) {
            if (e == a || e == b || e == c || e == d) continue;
            LD s = insideSphere(p, t, e);
            if (s > 0) empty = false;
            closest = std::min(closest, std::fabs(s));
          }
          if (empty) {
            if (closest < 1e-12L) ++*nearTies;
            cells.push_back(t);
          }
        }
  std::sort(cells.begin(), cells.end());
  return cells;
}

Edges edgesOfCells(const std::vector<std::array<int, 4>>& cells) {
  Edges e;
  for (const auto& t : cells)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) e.emplace_back(t[i], t[j]);
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

void expectWellFormed(const Edges& e, int n) {
  for (size_t k = 0; k < e.size(); ++k) {
    ASSERT_GE(e[k].first, 0);
    ASSERT_LT(e[k].first, e[k].second);
    ASSERT_LT(e[k].second, n);
    if (k) ASSERT_LT(e[k - 1], e[k]) << "not sorted or not unique at " << k;
  }
}

bool connected(const Edges& e, int n) {
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (auto [a, b] : e) parent[find(a)] = find(b);
  int roots = 0;
  for (int i = 0; i < n; ++i) roots += find(i) == i;
  return roots <= 1;
}

}  // namespace

TEST(InteractionMesh, MatchesBruteForceDelaunayOnRandomPoints) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    const int n = 24;
    auto p = randomPoints(n, seed);
    int nearTies = 0;
    auto ref = bruteForceDelaunay(p, n, &nearTies);
    ASSERT_EQ(nearTies, 0) << "seed " << seed << ": reference not decisive, pick another seed";
    auto cells = delaunayTetrahedra(p.data(), n);
    EXPECT_EQ(cells, ref) << "seed " << seed;
    EXPECT_EQ(interactionMeshEdges(p.data(), n), edgesOfCells(ref)) << "seed " << seed;
  }
}

TEST(InteractionMesh, EmptySpherePropertyOnLargerRandomSets) {
  for (unsigned seed : {11u, 12u}) {
    const int n = 200;
    auto p = randomPoints(n, seed, 2.0);
    auto cells = delaunayTetrahedra(p.data(), n);
    ASSERT_FALSE(cells.empty());
    for (const auto& t : cells)
      for (int e = 0; e < n; ++e) {
        if (e == t[0] || e == t[1] || e == t[2] || e == t[3]) continue;
        ASSERT_LE(insideSphere(p, t, e), 1e-12L) << "point " << e << " inside a cell's circumsphere";
      }
    // every triangle of the tetrahedralization is shared by at most two cells
    std::map<std::array<int, 3>, int> faces;
    for (const auto& t : cells)
      for (int skip = 0; skip < 4; ++skip) {
        std::array<int, 3> f;
        for (int i = 0, k = 0; i < 4; ++i)
          if (i != skip) f[k++] = t[i];
        ++faces[f];
      }
    for (const auto& [f, count] : faces) ASSERT_LE(count, 2);
    EXPECT_EQ(interactionMeshEdges(p.data(), n), edgesOfCells(cells));
  }
}

TEST(InteractionMesh, TrivialSizes) {
  EXPECT_TRUE(interactionMeshEdges(nullptr, 0).empty());
  double one[] = {1, 2, 3};
  EXPECT_TRUE(interactionMeshEdges(one, 1).empty());
  double two[] = {0, 0, 0, 1, 0, 0};
  EXPECT_EQ(interactionMeshEdges(two, 2), (Edges{{0, 1}}));
  double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(interactionMeshEdges(tet, 4), (Edges{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(delaunayTetrahedra(tet, 4).size(), 1u);
}

TEST(InteractionMesh, RejectsNonFinite) {
  double p[] = {0, 0, 0, 1, 0, 0, 0, NAN, 0, 0, 0, 1};
  EXPECT_THROW(interactionMeshEdges(p, 4), std::invalid_argument);
  p[7] = INFINITY;
  EXPECT_THROW(interactionMeshEdges(p, 4), std::invalid_argument);
}

TEST(InteractionMesh, ExactDuplicatesConnectToTheirRepresentative) {
  auto p = randomPoints(30, 7);
  const int base = 30;
  // append duplicates of points 3, 3 and 10
  for (int src : {3, 3, 10})
    for (int k = 0; k < 3; ++k) p.push_back(p[3 * src + k]);
  const int n = base + 3;
  auto withDup = interactionMeshEdges(p.data(), n);
  auto without = interactionMeshEdges(p.data(), base);
  expectWellFormed(withDup, n);
  Edges expected = without;
  expected.push_back({3, 30});
  expected.push_back({3, 31});
  expected.push_back({10, 32});
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(withDup, expected);
  // the representative is the lowest index even when the duplicate comes first
  double q[] = {5, 5, 5, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 5, 5, 5};
  auto e = interactionMeshEdges(q, 6);
  EXPECT_TRUE(std::binary_search(e.begin(), e.end(), std::make_pair(0, 5)));
  for (auto [a, b] : e) EXPECT_TRUE(b != 5 || a == 0);
  // all points equal: a star on index 0
  double same[] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(interactionMeshEdges(same, 3), (Edges{{0, 1}, {0, 2}}));
}

TEST(InteractionMesh, CoplanarPointsGive2dDelaunay) {
  // a jittered grid in the plane z = 0.3 (jitter avoids cocircular squares)
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> j(-0.1, 0.1);
  std::vector<double> p;
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 4; ++y) {
      p.push_back(x + j(rng));
      p.push_back(y + j(rng));
      p.push_back(0.3);
    }
  const int n = int(p.size() / 3);
  auto e = interactionMeshEdges(p.data(), n);
  expectWellFormed(e, n);
  EXPECT_TRUE(delaunayTetrahedra(p.data(), n).empty());
  EXPECT_TRUE(connected(e, n));
  // brute-force 2D Delaunay: the edges of all triangles whose circumcircle holds no other point
  auto incircle = [&](int a, int b, int c, int d) {  // > 0: d inside circle abc
    auto P = [&](int i) { return std::array<LD, 2>{p[3 * i], p[3 * i + 1]}; };
    auto A = P(a), B = P(b), C = P(c), D = P(d);
    LD o = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]);
    auto r = [&](std::array<LD, 2> q) {
      return std::array<LD, 3>{q[0] - D[0], q[1] - D[1],
                               (q[0] - D[0]) * (q[0] - D[0]) + (q[1] - D[1]) * (q[1] - D[1])};
    };
    auto ra = r(A), rb = r(B), rc = r(C);
    LD det = det3(ra[0], ra[1], ra[2], rb[0], rb[1], rb[2], rc[0], rc[1], rc[2]);
    return o > 0 ? det : -det;
  };
  Edges ref;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        bool empty = true;
        for (int d = 0; d < n && empty; ++d)
          if (d != a && d != b && d != c) {
            LD s = incircle(a, b, c, d);
            ASSERT_GT(std::fabs(s), 1e-12L) << "near-cocircular reference";
            empty = s < 0;
          }
        if (empty) ref.insert(ref.end(), {{a, b}, {a, c}, {b, c}});
      }
  std::sort(ref.begin(), ref.end());
  ref.erase(std::unique(ref.begin(), ref.end()), ref.end());
  EXPECT_EQ(e, ref);
}

TEST(InteractionMesh, CollinearPointsGiveAChain) {
  // points on a line, shuffled
  std::vector<int> order = {3, 0, 5, 1, 4, 2};
  std::vector<double> p;
  for (int k : order) {
    p.push_back(1.0 + 0.5 * k);
    p.push_back(2.0 - 0.25 * k);
    p.push_back(0.125 * k);
  }
  auto e = interactionMeshEdges(p.data(), 6);
  // consecutive along the line: positions k and k+1 -> input indices
  std::vector<int> at(6);
  for (int i = 0; i < 6; ++i) at[order[i]] = i;
  Edges expected;
  for (int k = 0; k + 1 < 6; ++k) expected.push_back({std::min(at[k], at[k + 1]), std::max(at[k], at[k + 1])});
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(e, expected);
}

TEST(InteractionMesh, TPoseSkeletonWithManyCoplanarJoints) {
  // Two T-posed skeletons facing each other: spine, arms and legs all in the plane z = zc,
  // end sites of the feet and the head stick out of it.
  std::vector<double> p;
  auto add = [&](double x, double y, double z) {
    p.push_back(x);
    p.push_back(y);
    p.push_back(z);
  };
  for (double zc : {0.0, 0.8}) {
    for (double y : {0.0, 0.45, 0.9, 1.0, 1.2, 1.35, 1.5, 1.6}) add(0.0, y, zc);      // spine + head
    for (double x : {0.15, 0.3, 0.55, 0.8, 0.95}) add(x, 1.4, zc), add(-x, 1.4, zc);  // arms
    for (double y : {0.95, 0.5, 0.08}) add(0.1, y, zc), add(-0.1, y, zc);             // legs
    add(0.1, 0.0, zc + 0.15), add(-0.1, 0.0, zc + 0.15);                              // toes
    add(0.0, 1.7, zc + 0.1);                                                          // nose
  }
  const int n = int(p.size() / 3);
  auto e = interactionMeshEdges(p.data(), n);
  expectWellFormed(e, n);
  EXPECT_TRUE(connected(e, n));
  auto cells = delaunayTetrahedra(p.data(), n);
  ASSERT_FALSE(cells.empty());
  // every cell is non-degenerate and has an empty circumsphere (up to the cospherical ties
  // this symmetric input has, hence the tolerance)
  for (const auto& t : cells) {
    EXPECT_GT(std::fabs(orient(&p[3 * t[0]], &p[3 * t[1]], &p[3 * t[2]], &p[3 * t[3]])), 0.0L);
    for (int q = 0; q < n; ++q) {
      if (q == t[0] || q == t[1] || q == t[2] || q == t[3]) continue;
      EXPECT_LE(insideSphere(p, t, q), 1e-9L);
    }
  }
  EXPECT_EQ(e, edgesOfCells(cells));
  // the two characters are linked by the mesh
  bool cross = false;
  for (auto [a, b] : e) cross |= (a < n / 2) != (b < n / 2);
  EXPECT_TRUE(cross);
}

TEST(InteractionMesh, DeterministicAndOrderIndependent) {
  // A cube lattice: massively cospherical, so the result relies on CGAL's symbolic perturbation.
  std::vector<double> p;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z) p.insert(p.end(), {double(x), double(y), double(z)});
  const int n = 27;
  auto first = interactionMeshEdges(p.data(), n);
  for (int rep = 0; rep < 3; ++rep) EXPECT_EQ(interactionMeshEdges(p.data(), n), first);
  // permuting the input permutes the output, nothing else
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  std::mt19937 rng(42);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<double> q(3 * n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) q[3 * perm[i] + k] = p[3 * i + k];  // point i moves to perm[i]
  auto permuted = interactionMeshEdges(q.data(), n);
  Edges mapped;
  for (auto [a, b] : first) mapped.push_back({std::min(perm[a], perm[b]), std::max(perm[a], perm[b])});
  std::sort(mapped.begin(), mapped.end());
  EXPECT_EQ(permuted, mapped);
  // and random points too
  auto r = randomPoints(62, 99);
  EXPECT_EQ(interactionMeshEdges(r.data(), 62), interactionMeshEdges(r.data(), 62));
}
