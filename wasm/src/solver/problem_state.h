// Duet solver - what an energy term sees of a spacetime problem: its nodes (frames, free or
// fixed), which vertices are free and where they sit in the node's block of unknowns, and the
// current positions of every mesh vertex (scene vertices, then ground points).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A free node's unknowns are its free vertices: planted-foot vertices take their plant target
// and ground points stay put, so they are the "fixed share" of the terms that touch them. One
// block of unknowns per free node, n_b x 3 (x, y, z in columns), is the layout of the systems.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "solver/block_banded.h"
#include "solver/preprocess.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

class SystemCache;
class FrameTargets;

struct SolveContext {
  const SceneInput* scene = nullptr;
  const Preprocessed* pre = nullptr;
  const Settings* settings = nullptr;
  const Targets* targets = nullptr;
  SystemCache* cache = nullptr;  // optional
  // optional: makes the targets' per-frame arrays on demand (a problem asks for its frames')
  FrameTargets* frameTargets = nullptr;
};

struct ProblemNode {
  int frame = 0;
  bool free = false;
};

// One coefficient of a term's linear form sum_k c_k x_k: vertex of node (not block).
struct Coef {
  int node;
  int vertex;
  double c;
};

struct ProblemState {
  // source: frames * vertices * 3 positions; fixed nodes read their values from it and free
  // nodes their initial guess (planted vertices are then set to their plant targets). Frame f
  // is at source + (f - sourceFirst) * vertices * 3: a buffer of only the frames a problem reads
  // (a Lv0 chunk's stage) need not span the take.
  ProblemState(const SolveContext& ctx, std::vector<ProblemNode> nodes, const double* source, int sourceFirst = 0);

  SolveContext ctx;
  std::vector<ProblemNode> nodes;
  int M = 0;                   // mesh vertices (scene + ground)
  int V = 0;                   // scene vertices
  std::vector<double> xyz;     // nodes * M * 3 current positions
  std::vector<int> variable;   // nodes * M: index within the node's block, -1 if fixed
  std::vector<int> nodeBlock;  // node -> block (-1 for fixed nodes)
  std::vector<int> blockNode;  // block -> node
  std::vector<int> blockSize;
  // the free nodes start from the capture itself (Lv0, SP): unscaled bodies, so terms that
  // compare the geometry with the scaled radii (the capsules) wait for the first update
  bool startsFromReference = false;

  int blocks() const { return int(blockNode.size()); }
  // block b's Laplacian operator (frameLaplacian, preprocess.h: the scene keeps only the meshes),
  // made for every block at the first call and shared by the terms that read it
  const LaplacianOperator& laplacian(int b) const;
  int frameOf(int node) const { return nodes[node].frame; }
  double* pos(int node, int v) { return &xyz[(size_t(node) * M + v) * 3]; }
  const double* pos(int node, int v) const { return &xyz[(size_t(node) * M + v) * 3]; }
  Eigen::Vector3d at(int node, int v) const {
    const double* p = pos(node, v);
    return {p[0], p[1], p[2]};
  }
  int var(int node, int v) const { return variable[size_t(node) * M + v]; }
  // the reference (captured) position of scene vertex v in frame f
  const double* reference(int f, int v) const { return &ctx.scene->positions[(size_t(f) * V + v) * 3]; }

  // the free vertices' positions, per block n x 3 (the layout of the right-hand sides)
  std::vector<Eigen::MatrixXd> freePositions() const;
  void setFreePositions(const std::vector<Eigen::MatrixXd>& m);
  // the same stacked in one vector, block after block (each n x 3, column-major), written into
  // out's storage: an iteration's copies allocate nothing once out has its size
  void stackedFreePositions(Eigen::VectorXd& out) const;
  void setStackedFreePositions(const Eigen::VectorXd& v);

 private:
  mutable std::vector<LaplacianOperator> laplacians_;  // per block, once asked for
};

// The normal equations terms add to: A X = rhs, one matrix for x, y and z (n x 3 right-hand
// side per block). Without A only right-hand sides are built (the matrix is cached).
struct NormalEquations {
  BlockBandedMatrix* A = nullptr;
  std::vector<Eigen::MatrixXd>* rhs = nullptr;

  // w |sum_k c_k x_k - target|^2 on the coordinates in mask (bit c: coordinate c): A += w c c^T
  // over free vertices, rhs += w c (target - the fixed vertices' share). target may be null (0).
  void add(const ProblemState& s, const Coef* k, int n, double w, const double* target, int mask = 7);
  // The same for a row whose free coefficients all lie in block b: unknowns var[0..n), coefficients
  // c[0..n), residual = target - the fixed vertices' share (m). A_bb(i, j) += w c_i c_j and
  // rhs_b(i) += w c_i residual on the coordinates in mask. The Laplacian's, the bones' and most
  // contacts' rows are such rows, and most of a system's assembly. It allocates nothing and
  // cannot throw: declared so, its callers call it directly in WASM, not through the JS
  // exception trampoline (invoke_*) a call under a live destructor otherwise takes.
  void addWithinBlock(int b, const int* var, const double* c, int n, double w, const double residual[3],
                      int mask) noexcept;
  // rhs += wc * target at vertex of node's block (one coefficient of a constant-matrix term)
  void scatter(const ProblemState& s, int node, int vertex, double wc, const double* target) {
    const int i = s.var(node, vertex);
    if (i < 0) return;
    Eigen::MatrixXd& r = (*rhs)[s.nodeBlock[node]];
    r(i, 0) += wc * target[0];
    r(i, 1) += wc * target[1];
    r(i, 2) += wc * target[2];
  }
};

}  // namespace duet
