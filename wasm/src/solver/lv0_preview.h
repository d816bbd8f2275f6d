// Duet solver - the Lv0 preview of one segment: the in-between frames of keys[i]..keys[i+1]
// from the solved keyframes either side, before Lv1 solves them. The final preview (every
// chunk holding keys i-1..i+2 done) is Lv1's initial guess and context; a draft (the chunk's
// own keyframes after its first lv0 iterations, before its bone stages) only ever goes to the
// editor's live buffer, so the playhead shows a solved pose before the chunk's stages end.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

// keyPos[j], j = 0..3: the positions (vertices * 3) of keyframes keys[i - 1], keys[i], keys[i + 1],
// keys[i + 2] (clamped to the take). Writes frames keys[i] + 1 .. keys[i + 1] - 1 of out (frame f
// at out + f * vertices * 3):
//   p(f) = naive(f) + h00 d_i + h10 h m_i + h01 d_{i+1} + h11 h m_{i+1},   d_k = key(k) - naive(k),
// cubic Hermite on a = (f - k_i) / h, h = k_{i+1} - k_i (frames), with Catmull-Rom tangents
// m_i = (d_{i+1} - d_{i-1}) / (t_{i+1} - t_{i-1}) (one-sided at the ends): C1 across keyframes,
// so the fixed context frames either side of a window border lie on one smooth curve. Planted
// vertices sit at their plant targets. Positions in metres. The caller has made the targets of
// frames keys[i - 1] .. keys[i + 2] (FrameTargets::ensure).
void hermiteSegment(const SceneInput& scene, const Targets& targets, const std::vector<int>& keys, int i,
                    const double* const keyPos[4], double* out);

}  // namespace duet
