// Duet - the settings text as the engines read it: parseSettings (solver_codec.h), whose scalar
// keys are those of core/solver/settings-schema.js (generated settings_table.inc).
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "solver/types.h"

namespace duet {

Settings parseSolverSettings(const std::string& text, int characters);  // throws std::invalid_argument

}  // namespace duet
