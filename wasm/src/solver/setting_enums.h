// Duet solver - the words of the choice settings as C++ enums (core/solver/settings-schema.js
// names them; the generated settings_defaults.h and settings_table.inc read these).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace duet {

enum class Method { SP, MR };
// How an iteration treats the nonlinear terms (bones, contacts, capsules). LocalGlobal projects
// each onto its target (x_a - x_b -> l n) and keeps one matrix for x, y, z and every iteration,
// factorised once. GaussNewton linearises each along its current direction (n . (x_a - x_b) = l),
// which couples x, y and z, and factorises a new 3n-block system every iteration (the paper's
// formulation, Ho et al. 2010).
enum class Solver { LocalGlobal, GaussNewton };
enum class KeyframeMethod { FrameDecimation, CurveSimplification };

}  // namespace duet
