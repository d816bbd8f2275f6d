// Duet solver - a fixed prop a body rests on (a seat, a stool) is support, as planted feet are.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A body vertex rests on a fixed prop in frame f when, in the reference, it lies over the prop's
// top face (the face whose outward normal points most up, geometry/prop_box.h) within kRestHeight
// of it: decided from the reference, as the plants are, so each frame's support is known before
// the solve. Its ground projection then joins that character's support polygon (the balance term
// and the balance measure).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "solver/types.h"

namespace duet {

constexpr double kRestHeight = 0.15;  // metres above the top face: the hips of a sitting body

// The vertices of character c resting on a fixed prop in frame f (from the reference positions).
std::vector<int> restingVertices(const SceneInput& scene, int character, int frame);

}  // namespace duet
