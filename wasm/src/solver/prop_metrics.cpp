// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/prop_metrics.h"

#include <algorithm>
#include <array>
#include <sstream>

#include "geometry/prop_shape.h"
#include "geometry/support_polygon.h"
#include "solver/prop_support.h"
#include "solver/terms/balance_term.h"

namespace duet {
namespace {
Eigen::Vector3d at(const double* p, int V, int f, int v) {
  const double* q = p + (size_t(f) * V + v) * 3;
  return {q[0], q[1], q[2]};
}

// deepest overlap (metres, >= 0) of a body bone into any prop at frame f
double deepest(const SceneInput& s, const double* p, int f, const std::vector<double>& radius) {
  double worst = 0;
  for (const Prop& prop : s.props) {
    std::array<Eigen::Vector3d, 8> c;
    for (int k = 0; k < 8; k++) c[k] = at(p, s.vertices, f, prop.points[k]);
    const PropShape shape = shapeFromCorners(c, prop.hull);
    for (size_t i = 0; i < s.bones.size(); i++) {
      const double d =
          nearestSegmentShapePoint(shape, at(p, s.vertices, f, s.bones[i].a), at(p, s.vertices, f, s.bones[i].b))
              .box.distance;
      worst = std::max(worst, radius[i] - d);
    }
  }
  return worst;
}
}  // namespace

PropMetrics measureProps(const SceneInput& s, const Targets& tg, const double* p) {
  PropMetrics m;
  const int V = s.vertices, F = s.frames;
  const double* ref = s.positions.data();
  const int bodies = int(s.characters.size() - s.props.size());
  std::vector<double> unscaled;
  for (const Bone& b : s.bones) unscaled.push_back(b.radius);
  double change = 0;
  long pairs = 0;
  for (int f = 0; f < F; f++) {
    for (const Prop& prop : s.props) {
      for (int a : prop.points) {
        for (int v = 0; v < V; v++) {
          if (s.vertexCharacter[v] >= bodies) continue;
          const double dr = (at(ref, V, f, a) - at(ref, V, f, v)).norm();
          if (dr >= kPropContactRadius) continue;
          change += std::abs((at(p, V, f, a) - at(p, V, f, v)).norm() - dr);
          pairs++;
        }
        if (prop.fixed) {
          const double moved = (at(p, V, f, a) - at(ref, V, f, a)).norm();
          m.fixedDisplacementMaxMm = std::max(m.fixedDisplacementMaxMm, 1000 * moved);
        }
      }
      if (prop.fixed) continue;
      for (size_t i = 0; i < prop.points.size(); i++)
        for (size_t j = i + 1; j < prop.points.size(); j++) {
          const int a = prop.points[i], b = prop.points[j];
          const double l = tg.vertexScale[a] * (at(ref, V, f, a) - at(ref, V, f, b)).norm();
          if (l < 1e-9) continue;
          const double e = std::abs((at(p, V, f, a) - at(p, V, f, b)).norm() - l) / l;
          m.rigidityMaxPct = std::max(m.rigidityMaxPct, 100 * e);
        }
    }
    m.penetrationMaxMm = std::max(m.penetrationMaxMm, 1000 * deepest(s, p, f, tg.boneRadius));
    m.referencePenetrationMaxMm = std::max(m.referencePenetrationMaxMm, 1000 * deepest(s, ref, f, unscaled));
  }
  m.contactPairs = int(pairs / std::max(1, F));
  m.contactChangeMm = pairs ? 1000 * change / double(pairs) : 0;
  return m;
}

std::vector<BalanceMetrics> measureBalances(const SceneInput& s, const Preprocessed& pre, const Targets& tg,
                                            const std::vector<const double*>& motions) {
  const int V = s.vertices;
  std::vector<BalanceMetrics> out(motions.size());
  std::vector<int> inside(motions.size(), 0);
  std::vector<Eigen::Vector2d> pts;
  for (int f = 0; f < s.frames; f++) {
    for (size_t c = 0; c < s.characters.size(); c++) {
      if (pre.massWeights[c].empty()) continue;
      std::vector<int> planted;
      for (const Foot& foot : s.characters[c].feet)
        for (int v : {foot.ankle, foot.toe})
          if (v >= 0 && tg.planted[size_t(f) * V + v]) planted.push_back(v);
      const std::vector<int> resting = restingVertices(s, int(c), f);
      if (planted.empty() && resting.empty()) continue;
      for (size_t k = 0; k < motions.size(); k++) {
        const double* p = motions[k];
        pts.clear();
        for (int v : planted) {
          const Eigen::Vector3d q = at(p, V, f, v);
          for (int sx : {-1, 1})
            for (int sz : {-1, 1}) pts.emplace_back(q.x() + sx * kFootHalfWidth, q.z() + sz * kFootHalfWidth);
        }
        for (int v : resting) pts.emplace_back(at(p, V, f, v).x(), at(p, V, f, v).z());
        Eigen::Vector2d cog(0, 0);
        for (auto [v, w] : pre.massWeights[c]) cog += w * Eigen::Vector2d(at(p, V, f, v).x(), at(p, V, f, v).z());
        const double mm = 1000 * (closestPointInPolygon(supportPolygon(pts), cog) - cog).norm();
        BalanceMetrics& m = out[k];
        m.frames++;
        if (mm <= kBalanceToleranceMm) inside[k]++;
        m.worstMm = std::max(m.worstMm, mm);
      }
    }
  }
  for (size_t k = 0; k < motions.size(); k++)
    out[k].supportedShare = out[k].frames ? double(inside[k]) / out[k].frames : 1;
  return out;
}

BalanceMetrics measureBalance(const SceneInput& s, const Preprocessed& pre, const Targets& tg, const double* p) {
  return measureBalances(s, pre, tg, {p}).front();
}

PropReport measurePropReport(const SceneInput& s, const Preprocessed& pre, const Targets& tg, const double* positions,
                             InputBalance* input, bool withNaive) {
  PropReport out;
  std::vector<const double*> motions = {positions};
  if (withNaive) motions.push_back(tg.naive.data());
  if (!s.props.empty())
    for (const double* p : motions) out.props.push_back(measureProps(s, tg, p));
  const bool inputKnown = input && input->known && input->planted == tg.planted;
  if (!inputKnown) motions.push_back(s.positions.data());
  out.balance = measureBalances(s, pre, tg, motions);
  if (inputKnown) {
    out.balance.push_back(input->balance);
  } else if (input) {
    *input = {tg.planted, out.balance.back(), true};
  }
  return out;
}

std::string withPropMeasures(const std::string& report, const SceneInput& s, const PropReport& measures) {
  std::ostringstream o;
  o.precision(9);
  auto props = [&](const PropMetrics& m) {
    o << "{\"contactPairs\":" << m.contactPairs << ",\"contactChangeMm\":" << m.contactChangeMm
      << ",\"penetrationMaxMm\":" << m.penetrationMaxMm
      << ",\"referencePenetrationMaxMm\":" << m.referencePenetrationMaxMm
      << ",\"fixedDisplacementMaxMm\":" << m.fixedDisplacementMaxMm << ",\"rigidityMaxPct\":" << m.rigidityMaxPct
      << '}';
  };
  auto balance = [&](const BalanceMetrics& m) {
    o << "{\"frames\":" << m.frames << ",\"supportedShare\":" << m.supportedShare << ",\"worstMm\":" << m.worstMm
      << ",\"toleranceMm\":" << kBalanceToleranceMm << '}';
  };
  if (!s.props.empty()) {
    o << ",\"props\":{\"count\":" << s.props.size() << ",\"contactRadius\":" << kPropContactRadius << ",\"result\":";
    props(measures.props[0]);
    o << ",\"naive\":";
    props(measures.props[1]);
    o << '}';
  }
  o << ",\"balance\":{\"result\":";
  balance(measures.balance[0]);
  o << ",\"naive\":";
  balance(measures.balance[1]);
  o << ",\"input\":";
  balance(measures.balance[2]);
  o << '}';
  const size_t close = report.find_last_of('}');
  if (close == std::string::npos) return report;
  return report.substr(0, close) + o.str() + report.substr(close);
}

}  // namespace duet
