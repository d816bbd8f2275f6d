// Duet solver - the positional terms: one vertex pulled toward a target point.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_P = wP sum_frames sum_characters |x_root - naive_root|^2     morph layout      (metres^2)
//   E_F = wF sum_approaches alpha |x_v - target|^2                  foot-plant approach
//   E_E = sum_edits w_e phi(t) |x_v - target|^2                     posture edits
// Layout: each root toward its naive-retarget position (during a morph, from the reference
// toward it), weak (0.02), so the mesh, not the layout, decides where the bodies stand.
// Approach: for 0.15 s around each plant phase the foot is pulled along its naive path shifted
// by the plant's offset, alpha fading with the distance to the phase (Targets::approach), so a
// plant's fixed position is not a velocity spike. Edits: phi = 1 - |t - t_e| / (fade + 1)
// inside the edit's fades, w_e the edit's weight or Weights::edit. Approach and edit targets
// are constant (in the constant right-hand side); the layout's moves with the morph.
#pragma once

#include "solver/terms/term.h"

namespace duet {

class LayoutTerm : public WeightedTerm {
 public:
  explicit LayoutTerm(const Settings& st) : WeightedTerm(st.weights.position) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;
};

class ApproachTerm : public WeightedTerm {
 public:
  explicit ApproachTerm(const Settings& st) : WeightedTerm(st.weights.approach) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  double energy(const ProblemState& s) const override;
};

class EditTerm : public WeightedTerm {
 public:
  explicit EditTerm(const Settings& st) : WeightedTerm(st.weights.edit), edits_(&st.edits) {}
  void appendKey(const ProblemState& s, std::string& key) const override;
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  double energy(const ProblemState& s) const override;

 private:
  const std::vector<PositionEdit>* edits_;
};

}  // namespace duet
