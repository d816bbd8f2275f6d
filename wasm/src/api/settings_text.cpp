// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/settings_text.h"

#include "api/solver_codec.h"

namespace duet {

Settings parseSolverSettings(const std::string& text, int characters) { return parseSettings(text, characters); }

}  // namespace duet
