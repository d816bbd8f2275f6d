// Duet solver - the table of the spacetime objective's energy terms.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// E = sum over the table's rows of each term's energy. To add a term: one file under terms/
// (a Term subclass with its formula and units in its header comment) and one row in
// term_table.cpp. The rows' order is the order the terms add to the systems (it decides the
// rounding of shared matrix entries, so reordering rows changes results in the last bits).
#pragma once

#include <memory>
#include <vector>

#include "solver/terms/term.h"

namespace duet {

struct TermRow {
  const char* name;
  EnergyUse use;
  std::unique_ptr<Term> (*make)(const Settings& settings);
};

const std::vector<TermRow>& termTable();

struct NamedTerm {
  const char* name;
  EnergyUse use;
  std::unique_ptr<Term> term;
};

// One instance of every row's term for a problem (terms keep per-problem state: active sets,
// fitted rotations, this iteration's targets).
std::vector<NamedTerm> makeTerms(const Settings& settings);

}  // namespace duet
