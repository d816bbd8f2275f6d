// Duet - a run's report with its measures: what the solver handle (duet_solver_api.cpp) and
// duet-native solve make after each solve.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// reportJson (solver_codec.h) with the measures of the result and of the naive retarget
// (solver/metrics.h), then "fidelity" (solver/fidelity.h), then "props" and "balance"
// (solver/prop_metrics.h). The three groups read the motions and share nothing they write: they run
// as tasks on the run's threads (RetargetResult::threads), each summing in its own order, so the
// report does not depend on the count.
#pragma once

#include <string>

#include "solver/retarget.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

// targets: the run's (Retargeter::run's targetsOut); r keeps the scene's reference measures
std::string measuredReport(Retargeter& r, const Targets& targets, const Settings& settings,
                           const RetargetResult& result);

}  // namespace duet
