// Duet - the settings text as the engines read it: parseSettings (solver_codec.h) plus the keys
// the fidelity work added, which are taken out of the text before parseSettings sees it
// (solver_codec.cpp is being reshaped on another branch; these fold into it after the merge):
//   cleanFootSkate=0|1   plants held at the mean of their phase (1) instead of following the
//                        scaled reference foot (0, default: the input's own motion is kept)
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "solver/types.h"

namespace duet {

Settings parseSolverSettings(const std::string& text, int characters);  // throws std::invalid_argument

// The settings of a scene with props: the text names the bodies only (scale, segmentScale); each
// prop then takes its scaleWith character's uniform scale (a fixed prop and one without: 1).
Settings parseSolverSettings(const std::string& text, const SceneInput& scene);

}  // namespace duet
