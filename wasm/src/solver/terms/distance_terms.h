// Duet solver - the distance terms: bone lengths and inter-character contacts.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_B = wB sum_frames sum_bones beta_i (|x_a - x_b| - l_i)^2                      (metres^2)
//     l_i = Targets::boneLength (user scale x lengthScale x reference length), beta_i
//     = Preprocessed::boneWeight (relative residuals: a finger is held like a femur)
//   E_C = wC sum_frames sum_contacts gamma (|x_a - x_b| - s d_ref - g)^2             (metres^2)
//     pairs of different characters closer than 25 cm in the reference keep their distance
//     scaled by their vertices' mean user scale s (Targets::contactScale: not a target rig's
//     lengthScale), gamma = Contact::weight (ours; BENCHMARKS.md); with collisions on, the target
//     grows by g = max(0, s_ij - d_ij) over the capsule pairs (i, j) of a bone at x_a and one at x_b
//     (capsule_term.h: s the rigs' radii less the capture's own overlap, d the pair's reference
//     segment distance, scaled): where the rigs' skins are fatter than the capture's capsules
//     the contacts give way by what the capsules need, rather than fight the capsule term (a
//     hand clasp's contacts hold the hands' segments at the capture's distance; g is 0, and not computed,
//     where every capsule is the capture's own: a scaled copy)
// Local step: the current direction n of d = x_a - x_b gives the target l n (w |d - l n|^2,
// constant matrix); Gauss-Newton linearises along n. During a morph l moves from the reference.
#pragma once

#include "solver/terms/term.h"

namespace duet {

// r = |a - b| - l, with dr/da = n, dr/db = -n
double distanceResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double l, Eigen::Vector3d* n = nullptr);

class BoneTerm : public WeightedTerm {
 public:
  explicit BoneTerm(const Settings& st) : WeightedTerm(st.weights.bone) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;
};

class ContactTerm : public WeightedTerm {
 public:
  explicit ContactTerm(const Settings& st) : WeightedTerm(st.weights.contact), collisions_(st.collisions) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  struct BoneAdjacency {
    std::vector<std::vector<int>> vertexBones;  // per scene vertex: the bones ending at it
    std::vector<char> checked;                  // bones x bones: a capsule pair the capsule term checks
  };
  static BoneAdjacency adjacencyOf(const ProblemState& s);
  // whether any capsule is fatter or thinner than the capture's (a rig's skin): else every g is 0
  static bool radiiDiffer(const SceneInput& scene);
  // the adjacency, built on first use (a term belongs to one problem, solved on one thread)
  const BoneAdjacency& adjacency(const ProblemState& s) const;
  bool gapsOn(const ProblemState& s) const { return collisions_ && radiiDiffer(*s.ctx.scene); }
  // g of the formula: what a contact's target grows by at frame f under the morph mu
  static double capsuleGap(const ProblemState& s, const BoneAdjacency& adj, const Preprocessed::Contact& c, int f,
                           double mu);
  void prepareGaps(const ProblemState& s, double mu);
  bool collisions_;
  mutable BoneAdjacency adjacency_;
  std::vector<std::vector<double>> gap_;  // per block, per contact of its frame
  double gapMu_ = -1;
};

}  // namespace duet
