// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/problem_state.h"

#include <algorithm>
#include <stdexcept>

#include "solver/frame_targets.h"

namespace duet {

namespace {
// A planted vertex moved to its target carries its free descendants along (x += the plant's
// move): else the first local step reads a bone from the moved vertex to a child left where the
// source had it, and a leaf (the toe tip, held by nothing stiffer than the Laplacian) keeps
// that turn for many iterations: measured on CMU 22/23 #17 at 1.2 / 0.85, the Lead's toe tips
// 55-87 degrees off the naive pose after Lv0's 10 iterations, 3-5 cm still after 60. Bones run
// parent before child (core/solver/solver-input.js walks each hierarchy from its root).
void carryFromPlants(const SceneInput& s, const uint8_t* planted, const double* source, double* x) {
  std::vector<Eigen::Vector3d> move(s.vertices, Eigen::Vector3d::Zero());
  std::vector<char> moved(planted, planted + s.vertices);
  for (int v = 0; v < s.vertices; v++)
    if (planted[v]) move[v] = Eigen::Vector3d(x + 3 * v) - Eigen::Vector3d(source + 3 * v);
  for (const Bone& b : s.bones) {
    if (!moved[b.a] || moved[b.b]) continue;
    moved[b.b] = 1;
    move[b.b] = move[b.a];
    for (int c = 0; c < 3; c++) x[3 * b.b + c] += move[b.a][c];
  }
}
}  // namespace

ProblemState::ProblemState(const SolveContext& context, std::vector<ProblemNode> problemNodes, const double* source,
                           int sourceFirst)
    : ctx(context), nodes(std::move(problemNodes)) {
  const SceneInput& s = *ctx.scene;
  const Preprocessed& pre = *ctx.pre;
  const Targets& tg = *ctx.targets;
  V = s.vertices;
  M = pre.meshVertices;
  startsFromReference = source == s.positions.data() && sourceFirst == 0;
  const int N = int(nodes.size());
  if (ctx.frameTargets && N > 0) ctx.frameTargets->ensure(nodes.front().frame, nodes.back().frame);
  xyz.assign(size_t(N) * M * 3, 0.0);
  variable.assign(size_t(N) * M, -1);
  nodeBlock.assign(N, -1);
  for (int t = 0; t < N; t++) {
    const int f = nodes[t].frame;
    if (f < 0 || f >= s.frames) throw std::invalid_argument("a problem node lies outside the clip");
    if (f < sourceFirst) throw std::invalid_argument("a problem node lies before its source's first frame");
    if (t > 0 && f <= nodes[t - 1].frame)
      throw std::invalid_argument("problem nodes must be in increasing frame order");
    const double* from = source + size_t(f - sourceFirst) * V * 3;
    std::copy_n(from, V * 3, pos(t, 0));
    std::copy_n(pre.groundAt(f), pre.groundCount * 3, pos(t, V));
    if (!nodes[t].free) continue;
    if (!blockNode.empty() && blockNode.back() != t - 1) throw std::invalid_argument("free nodes must be consecutive");
    int n = 0;
    for (int v = 0; v < V; v++) {
      if (tg.planted[size_t(f) * V + v]) {
        std::copy_n(&tg.plantTarget[(size_t(f) * V + v) * 3], 3, pos(t, v));
      } else {
        variable[size_t(t) * M + v] = n++;
      }
    }
    carryFromPlants(s, &tg.planted[size_t(f) * V], from, pos(t, 0));
    nodeBlock[t] = int(blockNode.size());
    blockNode.push_back(t);
    blockSize.push_back(n);
  }
}

const LaplacianOperator& ProblemState::laplacian(int b) const {
  if (laplacians_.empty()) {
    laplacians_.reserve(blockNode.size());
    for (int node : blockNode) laplacians_.push_back(frameLaplacian(*ctx.scene, *ctx.pre, nodes[node].frame));
  }
  return laplacians_[size_t(b)];
}

std::vector<Eigen::MatrixXd> ProblemState::freePositions() const {
  std::vector<Eigen::MatrixXd> m(blockSize.size());
  for (size_t b = 0; b < blockSize.size(); b++) {
    m[b].resize(blockSize[b], 3);
    for (int v = 0; v < V; v++) {
      const int i = var(blockNode[b], v);
      if (i >= 0) m[b].row(i) = Eigen::RowVector3d(pos(blockNode[b], v));
    }
  }
  return m;
}

void ProblemState::setFreePositions(const std::vector<Eigen::MatrixXd>& m) {
  for (size_t b = 0; b < blockSize.size(); b++)
    for (int v = 0; v < V; v++) {
      const int i = var(blockNode[b], v);
      if (i < 0) continue;
      double* p = pos(blockNode[b], v);
      p[0] = m[b](i, 0);
      p[1] = m[b](i, 1);
      p[2] = m[b](i, 2);
    }
}

namespace {
// fn(position, x): each free scene vertex's position (3 doubles) and where its x goes in the stacked
// vector (its y n further, its z 2n, n its block's free vertices)
template <class State, class Fn>
void forEachStackedFree(State& s, Fn&& fn) {
  Eigen::Index o = 0;
  for (size_t b = 0; b < s.blockSize.size(); o += 3 * s.blockSize[b], b++)
    for (int v = 0; v < s.V; v++) {
      const int i = s.var(s.blockNode[b], v);
      if (i >= 0) fn(s.pos(s.blockNode[b], v), o + i, Eigen::Index(s.blockSize[b]));
    }
}
}  // namespace

void ProblemState::stackedFreePositions(Eigen::VectorXd& out) const {
  Eigen::Index count = 0;
  for (int n : blockSize) count += 3 * n;
  out.resize(count);
  forEachStackedFree(*this, [&](const double* p, Eigen::Index x, Eigen::Index n) {
    for (int c = 0; c < 3; c++) out[x + c * n] = p[c];
  });
}

void ProblemState::setStackedFreePositions(const Eigen::VectorXd& v) {
  forEachStackedFree(*this, [&](double* p, Eigen::Index x, Eigen::Index n) {
    for (int c = 0; c < 3; c++) p[c] = v[x + c * n];
  });
}

void NormalEquations::addWithinBlock(int b, const int* var, const double* c, int n, double w, const double residual[3],
                                     int mask) noexcept {
  Eigen::MatrixXd& r = (*rhs)[b];
  double* const rhsData = r.data();
  const Eigen::Index ld = r.rows();
  for (int a = 0; a < n; a++) {
    const double wa = w * c[a];
    for (int k = 0; k < 3; k++)
      if (mask & (1 << k)) rhsData[var[a] + k * ld] += wa * residual[k];
  }
  if (!A) return;
  // entry (i, j) is at i + j * stride: the column offsets computed once per row (in pieces of
  // kPiece columns; a row of the solver has fewer), not once per pair
  constexpr int kPiece = 32;
  Eigen::Index offset[kPiece];
  double* const matrix = A->diag[b].data();
  const Eigen::Index stride = A->diag[b].rows();
  for (int e0 = 0; e0 < n; e0 += kPiece) {
    const int m = std::min(kPiece, n - e0);
    for (int e = 0; e < m; e++) offset[e] = var[e0 + e] * stride;
    for (int a = 0; a < n; a++) {
      const double wa = w * c[a];
      double* const row = matrix + var[a];
      for (int e = 0; e < m; e++) row[offset[e]] += wa * c[e0 + e];
    }
  }
}

void NormalEquations::add(const ProblemState& s, const Coef* k, int n, double w, const double* target, int mask) {
  // each coefficient's unknown and block looked up once, not once per pair (a Laplacian row has
  // about 13 coefficients: 169 pairs); the sums are the same, in the same order
  constexpr int kOnStack = 32;
  int varOnStack[kOnStack], blockOnStack[kOnStack];
  double coefOnStack[kOnStack];
  std::vector<int> varOnHeap, blockOnHeap;
  std::vector<double> coefOnHeap;
  int *var = varOnStack, *block = blockOnStack;
  double* coef = coefOnStack;  // the free coefficients, in order (var and block stay per coefficient)
  if (n > kOnStack) {
    varOnHeap.resize(n);
    blockOnHeap.resize(n);
    coefOnHeap.resize(n);
    var = varOnHeap.data();
    block = blockOnHeap.data();
    coef = coefOnHeap.data();
  }
  double fixedSum[3] = {0, 0, 0};
  int oneBlock = -1;  // the block of every free coefficient, or -2 when they are in several
  int freeCount = 0;
  for (int a = 0; a < n; a++) {
    var[a] = s.var(k[a].node, k[a].vertex);
    if (var[a] >= 0) {
      block[a] = s.nodeBlock[k[a].node];
      oneBlock = oneBlock == -1 || oneBlock == block[a] ? block[a] : -2;
      coef[freeCount++] = k[a].c;
      continue;
    }
    const double* p = s.pos(k[a].node, k[a].vertex);
    for (int c = 0; c < 3; c++) fixedSum[c] += k[a].c * p[c];
  }
  double residual[3];
  for (int c = 0; c < 3; c++) residual[c] = (target ? target[c] : 0.0) - fixedSum[c];
  if (oneBlock >= 0) {  // a row within one frame: its diagonal block only
    // var compacted to the free unknowns (block is not read on this path)
    int m = 0;
    for (int a = 0; a < n; a++)
      if (var[a] >= 0) var[m++] = var[a];
    addWithinBlock(oneBlock, var, coef, m, w, residual, mask);
    return;
  }
  for (int a = 0; a < n; a++) {
    const int i = var[a];
    if (i < 0) continue;
    const int ba = block[a];
    const double wa = w * k[a].c;
    for (int c = 0; c < 3; c++)
      if (mask & (1 << c)) (*rhs)[ba](i, c) += wa * residual[c];
    if (!A) continue;
    for (int b = 0; b < n; b++) {
      const int j = var[b];
      if (j < 0) continue;
      const int bb = block[b];
      const double v = wa * k[b].c;
      // bb < ba: the symmetric entry is added when the pair comes in the other order
      if (bb == ba)
        A->diag[ba](i, j) += v;
      else if (bb == ba + 1)
        A->up1[ba](i, j) += v;
      else if (bb == ba + 2)
        A->up2[ba](i, j) += v;
    }
  }
}

}  // namespace duet
