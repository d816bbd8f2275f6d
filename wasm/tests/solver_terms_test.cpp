// Tests of the energy terms through the objects the solver runs (terms/term_table.h): each
// term's gradient (J^T r, from its local-global and its Gauss-Newton system) against central
// finite differences of its energy; the reported objective is the sum of the terms' energies;
// local-global and Gauss-Newton reach the same minimum.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>

#include "solver/preprocess.h"
#include "solver/retarget.h"
#include "solver/spacetime_problem.h"
#include "solver/targets.h"
#include "solver/terms/rig_shape_term.h"
#include "solver_fixture.h"

using namespace duet;

namespace {

// A small problem whose every term is active: uneven node spacing with fixed end nodes (the
// temporal terms' fixed share), scaled bodies starting unscaled and shaken (bones and contacts
// off target, capsules overlapping), character 0 pushed off its feet (balance), one edit, one
// pin across the characters (its range and both fades inside the problem), and a
// moving box around character 0's left hand (its rigidity shaken, the hand's capsule inside it).
struct TermScene {
  SceneInput scene = fixture::twoCharacterScene(30);
  Preprocessed pre;
  Settings st;
  Targets tg;
  std::vector<double> source;
  std::vector<ProblemNode> nodes = {{10, false}, {11, true}, {13, true}, {14, true}, {16, false}};

  TermScene() {
    // character 1 lifts its left foot from frame 12: a plant ends inside the problem (approach)
    for (int f = 12; f < scene.frames; f++)
      for (int v : {17 + 12, 17 + 15}) scene.positions[(size_t(f) * scene.vertices + v) * 3 + 1] += 0.1 * (f - 11);
    // rig shapes: character 0's chest with its neck and shoulders, character 1's pelvis, taken
    // from frame 0 turned and stretched so they are off target
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
    auto at0 = [&](int v) { return Eigen::Vector3d(&scene.positions[size_t(v) * 3]); };
    auto cluster = [&](int c, int root, std::vector<int> points) {
      ShapeCluster k{c, 17 * c + root, {}};
      for (int p : points) {
        const Eigen::Vector3d o = 1.1 * turn * (at0(17 * c + p) - at0(17 * c + root));
        k.points.push_back({17 * c + p, p == 3 ? kHead : kArms, {o.x(), o.y(), o.z()}});
      }
      scene.shapeClusters.push_back(k);
    };
    cluster(0, 2, {3, 5, 8});
    cluster(1, 0, {1, 11, 13});
    fixture::addBoxProp(
        scene,
        [](int) {
          return std::array<double, 3>{0.45, 1.3, 0.05};
        },
        {0.1, 0.1, 0.1}, false, 0.02);
    pre = preprocess(scene, true);
    st.scale = {1.3, 0.8, 1.0};
    st.balance = true;
    st.edits.push_back({5, 13, {0.3, 1.5, 0.1}, 3, 3, 0.0});
    st.pins.push_back({7, 17 + 8, 12, 13, 1, 2, 0.0, 0.0});  // a hand on the other's shoulder
    tg = makeTargets(scene, pre, st);
    source = scene.positions;
    std::mt19937 rng(7);
    std::normal_distribution<double> N(0.0, 0.02);
    for (double& v : source) v += N(rng);
    for (int f = 0; f < scene.frames; f++)
      for (int v = 0; v < 17; v++) source[(size_t(f) * scene.vertices + v) * 3] += 0.25;
  }
  SolveContext ctx() const { return {&scene, &pre, &st, &tg, nullptr}; }
};

// 2 (A x + extras(x) - rhs): the local-global model's gradient at the current positions
Eigen::VectorXd localGlobalGradient(const ProblemState& s, const BlockBandedMatrix& A,
                                    const std::vector<Eigen::MatrixXd>& rhs, const std::vector<Extra>& extra) {
  std::vector<Eigen::MatrixXd> x = s.freePositions(), y;
  A.multiply(x, y);
  for (const Extra& e : extra) {
    Eigen::RowVector3d sum(0, 0, 0);
    for (const Coef& c : e.coefs)
      if (s.var(c.node, c.vertex) >= 0) sum += c.c * x[s.nodeBlock[c.node]].row(s.var(c.node, c.vertex));
    for (const Coef& c : e.coefs) {
      if (s.var(c.node, c.vertex) < 0) continue;
      for (int k = 0; k < 3; k++)
        if (e.mask & (1 << k)) y[s.nodeBlock[c.node]](s.var(c.node, c.vertex), k) += e.w * c.c * sum[k];
    }
  }
  std::vector<Eigen::VectorXd> parts;
  Eigen::Index n = 0;
  for (int b = 0; b < s.blocks(); b++) n += 3 * s.blockSize[b];
  Eigen::VectorXd g(n);
  for (int b = 0, o = 0; b < s.blocks(); b++)
    for (int i = 0; i < s.blockSize[b]; i++)
      for (int k = 0; k < 3; k++) g(o++) = 2 * (y[b](i, k) - rhs[b](i, k));
  return g;
}

// 2 (G x - r): the Gauss-Newton model's gradient at the current positions
Eigen::VectorXd gaussNewtonGradient(const ProblemState& s, const BlockBandedMatrix& A,
                                    const std::vector<Eigen::MatrixXd>& rhs, const std::vector<Extra>& extra,
                                    const std::vector<Directional>& directional) {
  BlockBandedMatrix G;
  std::vector<Eigen::MatrixXd> r, x, y;
  assembleGaussNewton(s, A, rhs, extra, directional, G, r);
  for (const Eigen::MatrixXd& m : s.freePositions()) {
    Eigen::MatrixXd t = m.transpose();
    x.push_back(Eigen::Map<Eigen::VectorXd>(t.data(), t.size()));
  }
  G.multiply(x, y);
  Eigen::VectorXd g(0);
  for (int b = 0; b < s.blocks(); b++) {
    g.conservativeResize(g.size() + y[b].size());
    g.tail(y[b].size()) = 2 * (y[b] - r[b]);
  }
  return g;
}

// d energy / d free positions, central differences, in the gradients' order
Eigen::VectorXd numericGradient(ProblemState& s, const Term& term) {
  std::vector<double> g;
  const double h = 1e-6;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    std::vector<int> vertexOf(s.blockSize[b]);
    for (int v = 0; v < s.V; v++)
      if (s.var(t, v) >= 0) vertexOf[s.var(t, v)] = v;
    for (int i = 0; i < s.blockSize[b]; i++)
      for (int k = 0; k < 3; k++) {
        double& p = s.pos(t, vertexOf[i])[k];
        const double p0 = p;
        p = p0 + h;
        const double ep = term.energy(s);
        p = p0 - h;
        const double em = term.energy(s);
        p = p0;
        g.push_back((ep - em) / (2 * h));
      }
  }
  return Eigen::Map<Eigen::VectorXd>(g.data(), Eigen::Index(g.size()));
}

}  // namespace

TEST(Terms, EveryGradientMatchesFiniteDifferencesInBothSolvers) {
  const TermScene setup;
  const std::vector<TermRow>& table = termTable();
  int energiesFromTheStep = 0;
  for (size_t k = 0; k < table.size(); k++) {
    ProblemState s(setup.ctx(), setup.nodes, setup.source.data());
    std::vector<NamedTerm> terms = makeTerms(setup.st);
    Term& term = *terms[k].term;
    BlockBandedMatrix A;
    A.resize(s.blockSize);
    std::vector<Eigen::MatrixXd> rhs;
    for (int n : s.blockSize) rhs.push_back(Eigen::MatrixXd::Zero(n, 3));
    NormalEquations constant{&A, &rhs};
    term.addConstant(s, constant);
    std::vector<Extra> extra;
    std::vector<Directional> directional;
    LocalStep step;
    step.iteration = 1;  // capsules join from the second iteration
    step.eq.rhs = &rhs;
    step.extra = &extra;
    step.directional = &directional;
    term.localStep(s, step);
    const double energy = term.energy(s);
    EXPECT_GT(energy, 0.0) << table[k].name << " is not exercised";
    // the energy a term leaves from its local step (the Anderson safeguard's) is energy()'s
    if (!std::isnan(step.energyHere)) {
      EXPECT_EQ(step.energyHere, energy) << table[k].name;
      energiesFromTheStep++;
    }
    const Eigen::VectorXd fd = numericGradient(s, term);
    const Eigen::VectorXd lg = localGlobalGradient(s, A, rhs, extra);
    const Eigen::VectorXd gn = gaussNewtonGradient(s, A, rhs, extra, directional);
    ASSERT_EQ(fd.size(), lg.size());
    const double tol = 1e-6 * (1.0 + fd.cwiseAbs().maxCoeff());
    EXPECT_LT((lg - fd).cwiseAbs().maxCoeff(), tol) << table[k].name << " (local-global), |g| " << fd.norm();
    EXPECT_LT((gn - fd).cwiseAbs().maxCoeff(), tol) << table[k].name << " (Gauss-Newton), |g| " << fd.norm();
  }
  EXPECT_GE(energiesFromTheStep, 2);  // the Laplacian's two rows: scene vertices and ground points
}

// The capture's own skeleton as the rig: a joint's children sit at fixed offsets in its frame,
// so clusters taken from one frame of a rigid motion cost nothing in every frame.
TEST(Terms, RigShapesOfTheReferenceCostNothing) {
  SceneInput scene = fixture::twoCharacterScene(12);
  const int V = scene.vertices;
  for (int f = 0; f < scene.frames; f++) {  // character 0 turns rigidly about its root
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05 * f, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d r0(&scene.positions[size_t(f) * V * 3]);
    for (int v = 1; v < 17; v++) {
      double* p = &scene.positions[(size_t(f) * V + v) * 3];
      const Eigen::Vector3d q = r0 + R * (Eigen::Vector3d(p) - r0);
      p[0] = q.x(), p[1] = q.y(), p[2] = q.z();
    }
  }
  ShapeCluster k{0, 2, {}};
  for (int p : {3, 5, 8}) {
    const Eigen::Vector3d o = Eigen::Vector3d(&scene.positions[size_t(p) * 3]) - Eigen::Vector3d(&scene.positions[6]);
    k.points.push_back({p, kArms, {o.x(), o.y(), o.z()}});
  }
  scene.shapeClusters.push_back(k);
  const Preprocessed pre = preprocess(scene, true);
  Settings st;
  const Targets tg = makeTargets(scene, pre, st);
  const SolveContext ctx{&scene, &pre, &st, &tg, nullptr};
  std::vector<ProblemNode> nodes;
  for (int f = 0; f < scene.frames; f++) nodes.push_back({f, true});
  ProblemState s(ctx, nodes, scene.positions.data());
  RigShapeTerm term(st);
  std::vector<Eigen::MatrixXd> rhs;
  for (int n : s.blockSize) rhs.push_back(Eigen::MatrixXd::Zero(n, 3));
  LocalStep step;
  step.eq.rhs = &rhs;
  term.localStep(s, step);
  EXPECT_LT(term.energy(s), 1e-20);
}

TEST(Terms, TheReportedObjectiveIsTheSumOfTheTermsEnergies) {
  const TermScene setup;
  Settings st = setup.st;
  st.traceEnergy = true;
  const SolveContext ctx{&setup.scene, &setup.pre, &st, &setup.tg, nullptr};
  std::vector<ProblemNode> nodes;
  for (int f = 0; f < setup.scene.frames; f++) nodes.push_back({f, true});
  SpacetimeProblem problem(ctx, nodes, setup.scene.positions.data());
  std::vector<double> out(setup.scene.positions.size());
  const auto stats = problem.solve(6, 0, out.data());
  ASSERT_EQ(stats.size(), 6u);
  for (const IterationStats& is : stats) {
    ASSERT_EQ(is.termEnergy.size(), termTable().size());
    double sum = 0;
    for (size_t k = 0; k < is.termEnergy.size(); k++)
      if (termTable()[k].use == EnergyUse::Objective) sum += is.termEnergy[k];
    EXPECT_EQ(is.energy, sum);
  }
  EXPECT_EQ(stats.back().energy, problem.objective());
  EXPECT_GT(stats.back().termEnergy[0], 0.0);
  // every term with a constant part is in the sum, the approach, edit and pin terms too, and the
  // scene exercises them (a plant ends inside the problem, an edit at frame 13, a pin 12-13)
  for (const char* name : {"approach", "edit", "pin"}) {
    size_t k = 0;
    while (k < termTable().size() && termTable()[k].name != std::string(name)) k++;
    ASSERT_LT(k, termTable().size()) << name;
    EXPECT_EQ(termTable()[k].use, EnergyUse::Objective) << name;
    EXPECT_GT(stats.back().termEnergy[k], 0.0) << name;
  }
}

// Both solvers stop where the gradient of the same objective vanishes: from the same start on
// a small problem they end at the same energy (1e-4 relative) and positions (1 mm). Collisions
// off (the active set depends on the path) and fixed Laplacian targets: with the fitted
// rotations both crawl along a flat valley (the bodies' common drift) for thousands of
// iterations. Gauss-Newton's backtracked steps need ~300 iterations here, local-global ~500.
TEST(Terms, LocalGlobalAndGaussNewtonReachTheSameMinimum) {
  Retargeter r(fixture::twoCharacterScene(6));
  auto run = [&](Solver solver, int iterations) {
    Settings st;
    st.method = Method::SP;
    st.scale = {1.2, 0.8};
    st.solver = solver;
    st.spIterations = iterations;
    st.collisions = false;
    st.rotationInvariant = false;
    st.traceEnergy = true;
    return r.run(st);
  };
  const RetargetResult lg = run(Solver::LocalGlobal, 1000), gn = run(Solver::GaussNewton, 400);
  const double elg = lg.spStats.back().energy, egn = gn.spStats.back().energy;
  EXPECT_NEAR(elg, egn, 1e-4 * egn) << "local-global " << elg << ", Gauss-Newton " << egn;
  double worst = 0;
  for (size_t q = 0; q < lg.positions.size(); q++)
    worst = std::max(worst, std::abs(lg.positions[q] - gn.positions[q]));
  EXPECT_LT(worst, 1e-3) << "metres";
  std::printf("energy: local-global %.9g, Gauss-Newton %.9g; largest position difference %.2g m\n", elg, egn, worst);
}

// A planted vertex moved to its target carries its free descendants (the toe under a planted
// ankle) by the same move in the initial guess; its parent and the rest stay at the source.
TEST(ProblemStateStart, APlantedVertexCarriesItsFreeDescendants) {
  SceneInput scene = fixture::twoCharacterScene(4);
  const Preprocessed pre = preprocess(scene, true);
  Settings st;
  Targets tg = makeTargets(scene, pre, st);
  const int V = scene.vertices, f = 2, ankle = 12, toe = 15, knee = 11;
  const Eigen::Vector3d move(0.05, 0.0, -0.03);
  std::fill(tg.planted.begin() + size_t(f) * V, tg.planted.begin() + size_t(f + 1) * V, uint8_t(0));
  tg.planted[size_t(f) * V + ankle] = 1;
  const Eigen::Vector3d at = Eigen::Vector3d(&scene.positions[(size_t(f) * V + ankle) * 3]) + move;
  std::copy_n(at.data(), 3, &tg.plantTarget[(size_t(f) * V + ankle) * 3]);
  const SolveContext ctx{&scene, &pre, &st, &tg, nullptr};
  ProblemState s(ctx, {{f, true}}, scene.positions.data());
  auto source = [&](int v) { return Eigen::Vector3d(&scene.positions[(size_t(f) * V + v) * 3]); };
  EXPECT_LT((s.at(0, ankle) - at).norm(), 1e-12);
  EXPECT_LT((s.at(0, toe) - (source(toe) + move)).norm(), 1e-12);
  EXPECT_LT((s.at(0, knee) - source(knee)).norm(), 1e-12);
  EXPECT_LT((s.at(0, 17 + toe) - source(17 + toe)).norm(), 1e-12);
  EXPECT_GE(s.var(0, toe), 0);  // still free: only its start moved
}

// The stacked free positions (the solve's Anderson vectors) are the per-block n x 3 matrices one after
// the other, column-major; setting them back moves exactly the free vertices.
TEST(ProblemStateStart, StackedFreePositionsAreTheBlocksInTheRightHandSideLayout) {
  const TermScene setup;
  ProblemState s(setup.ctx(), setup.nodes, setup.source.data());
  ASSERT_GT(s.blocks(), 1);
  Eigen::VectorXd v;
  s.stackedFreePositions(v);
  const std::vector<Eigen::MatrixXd> m = s.freePositions();
  Eigen::Index o = 0;
  for (const Eigen::MatrixXd& block : m) {
    ASSERT_LE(o + block.size(), v.size());
    EXPECT_EQ(v.segment(o, block.size()), Eigen::Map<const Eigen::VectorXd>(block.data(), block.size()));
    o += block.size();
  }
  EXPECT_EQ(o, v.size());
  const std::vector<double> before = s.xyz;
  s.setStackedFreePositions(v.array() + 1.0);
  for (int t = 0; t < int(setup.nodes.size()); t++)
    for (int u = 0; u < s.V; u++)
      for (int k = 0; k < 3; k++) {
        const double moved = s.pos(t, u)[k] - before[(size_t(t) * s.M + u) * 3 + k];
        EXPECT_DOUBLE_EQ(moved, s.var(t, u) >= 0 ? 1.0 : 0.0) << "node " << t << " vertex " << u;
      }
}

// NormalEquations::add against its formula, A += w c c^T and rhs += w c (target - fixed share) on
// the masked coordinates, for a row within one block (the addWithinBlock path the Laplacian's and
// the bones' rows take) and a row across two blocks (the band's off-diagonal block).
TEST(Terms, NormalEquationsAddTheRowsFormulaWithinAndAcrossBlocks) {
  const TermScene setup;
  ProblemState s(setup.ctx(), setup.nodes, setup.source.data());
  const double w = 0.7, target[3] = {0.2, -0.4, 0.9};
  const std::vector<std::vector<Coef>> rows = {
      {{1, 3, 1.0}, {1, 5, -0.25}, {0, 4, -0.5}, {1, 9, -0.25}},  // node 0 is fixed: its share moves to rhs
      {{1, 3, 1.0}, {2, 3, -1.0}, {0, 3, 0.5}},
  };
  for (const std::vector<Coef>& row : rows) {
    BlockBandedMatrix A;
    A.resize(s.blockSize);
    std::vector<Eigen::MatrixXd> rhs;
    for (int n : s.blockSize) rhs.push_back(Eigen::MatrixXd::Zero(n, 3));
    NormalEquations eq{&A, &rhs};
    eq.add(s, row.data(), int(row.size()), w, target, 5);  // x and z only
    Eigen::Vector3d fixedShare = Eigen::Vector3d::Zero();
    for (const Coef& k : row)
      if (s.var(k.node, k.vertex) < 0) fixedShare += k.c * s.at(k.node, k.vertex);
    std::vector<Eigen::MatrixXd> wantDiag, wantUp1, wantRhs;
    for (int b = 0; b < s.blocks(); b++) {
      wantDiag.push_back(Eigen::MatrixXd::Zero(A.diag[b].rows(), A.diag[b].cols()));
      wantUp1.push_back(Eigen::MatrixXd::Zero(A.up1[b].rows(), A.up1[b].cols()));
      wantRhs.push_back(Eigen::MatrixXd::Zero(rhs[b].rows(), 3));
    }
    for (const Coef& a : row) {
      const int i = s.var(a.node, a.vertex), ba = s.nodeBlock[a.node];
      if (i < 0) continue;
      for (int k : {0, 2}) wantRhs[ba](i, k) += w * a.c * (target[k] - fixedShare[k]);
      for (const Coef& b : row) {
        const int j = s.var(b.node, b.vertex), bb = s.nodeBlock[b.node];
        if (j < 0) continue;
        if (bb == ba) wantDiag[ba](i, j) += w * a.c * b.c;
        if (bb == ba + 1) wantUp1[ba](i, j) += w * a.c * b.c;
      }
    }
    for (int b = 0; b < s.blocks(); b++) {
      EXPECT_LT((A.diag[b] - wantDiag[b]).cwiseAbs().maxCoeff(), 1e-15) << "block " << b;
      if (wantUp1[b].size()) EXPECT_LT((A.up1[b] - wantUp1[b]).cwiseAbs().maxCoeff(), 1e-15) << "block " << b;
      EXPECT_LT((rhs[b] - wantRhs[b]).cwiseAbs().maxCoeff(), 1e-15) << "block " << b;
    }
    EXPECT_GT(wantRhs[0].cwiseAbs().maxCoeff(), 0.0);  // the row reached the system
  }
}
