// Duet solver - adaptive keyframes of a motion (the paper's section 5.1).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// positions: frames * vertices * 3 (metres). Both methods keep the first and last frame and
// never leave more than maxGap frames between consecutive keyframes (k1 - k0 <= maxGap).
//
// Frame Decimation (Li et al. 2005): repeatedly drop the keyframe whose removal adds the least
// reconstruction error, with a heap and local updates of the two neighbours' costs.
// Curve Simplification (Lim and Thalmann 2001, on 3D joint positions): split the segment with
// the largest deviation from its linear interpolation at that frame.
//
// reconstructionError is eq. 4: sum over frames and vertices of |p_rec - p_ori|^2 (m^2), the
// in-between frames linearly interpolated from the keyframes.
#pragma once

#include <vector>

namespace duet {

// count <= 0: as few keyframes as maxGap allows.
std::vector<int> frameDecimation(const double* positions, int frames, int vertices, int count, int maxGap);
std::vector<int> curveSimplification(const double* positions, int frames, int vertices, int count, int maxGap);

double reconstructionError(const double* positions, int frames, int vertices, const std::vector<int>& keyframes);

}  // namespace duet
