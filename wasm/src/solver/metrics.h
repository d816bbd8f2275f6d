// Duet solver - the measures of a retargeted motion (the paper's and ours).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// boneErrorPct       eq. 5: mean over frames and bones of |l_target - l| / l_target, in %.
// jointVelocityDiff  eq. 6: mean over frames i >= 1 and vertices of |v_i - v_ref,i|^2, with
//                    v_i = (p_i - p_{i-1}) / dt; unit (m/s)^2.
// contactErrorMm     inter-character vertex pairs closer than contactThreshold in the reference
//                    frame: mean | |p_a - p_b| - |r_a - r_b| | over those pairs and frames, mm.
// penetration        deepest overlap r1 + r2 - d of capsules of different characters (mm), and
//                    the frames with an overlap over 1 mm; the reference's own with unscaled radii.
// footSlideMm        per plant phase of each contact vertex, the largest horizontal distance from
//                    its position at the phase start; mean and max over phases, mm.
// laplacianEnergy    sum over frames of |L X - delta'|^2 with the scaled targets (m^2).
#pragma once

#include <vector>

#include "solver/preprocess.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

struct Metrics {
  double boneErrorPct = 0;
  std::vector<double> boneErrorPctPerCharacter;
  double jointVelocityDiff = 0;
  double contactErrorMm = 0;
  int contactPairs = 0;
  double penetrationMaxMm = 0;
  int penetrationFrames = 0;
  double referencePenetrationMaxMm = 0;
  int referencePenetrationFrames = 0;
  double footSlideMm = 0;
  double footSlideMaxMm = 0;
  double laplacianEnergy = 0;
  std::vector<double> boneErrorPctPerFrame;  // for plots
  // [character][frame], eq. 5 over that character's bones
  std::vector<std::vector<double>> boneErrorPctPerCharacterFrame;
};

Metrics measure(const SceneInput& scene, const Preprocessed& pre, const Targets& targets, const double* positions,
                double contactThreshold = 0.25);

// An inter-character vertex pair closer than the contact threshold in a reference frame, r = |r_a - r_b| (m).
struct ReferenceContact {
  int a, b;
  double r;
};

// What the measures read of the reference alone: the same for every run of a scene (Retargeter
// keeps it). Frame f's contacts are contacts[contactStart[f] .. contactStart[f + 1]), by a then b.
struct ReferenceMeasures {
  double contactThreshold = 0.25;
  std::vector<size_t> contactStart;
  std::vector<ReferenceContact> contacts;
  double penetrationMaxMm = 0;  // the reference's own overlaps, unscaled radii
  int penetrationFrames = 0;
};

ReferenceMeasures measureReference(const SceneInput& scene, const Preprocessed& pre, double contactThreshold = 0.25);

// measure() of each motion (the result and the naive retarget), in one pass over the frames: what
// depends on the reference only is read from ref, each frame's Laplacian and its scaled targets
// delta' are made once. Each motion's sums run in measure()'s order.
std::vector<Metrics> measureMotions(const SceneInput& scene, const Preprocessed& pre, const Targets& targets,
                                    const ReferenceMeasures& ref, const std::vector<const double*>& motions);

}  // namespace duet
