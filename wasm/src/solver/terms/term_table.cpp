// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/term_table.h"

#include "solver/terms/balance_term.h"
#include "solver/terms/capsule_term.h"
#include "solver/terms/distance_terms.h"
#include "solver/terms/laplacian_term.h"
#include "solver/terms/pin_contact_term.h"
#include "solver/terms/point_terms.h"
#include "solver/terms/prop_collision_term.h"
#include "solver/terms/prop_rigidity_term.h"
#include "solver/terms/rig_shape_term.h"
#include "solver/terms/temporal_terms.h"

namespace duet {
namespace {
template <class T>
std::unique_ptr<Term> make(const Settings& st) {
  return std::make_unique<T>(st);
}
std::unique_ptr<Term> sceneLaplacian(const Settings& st) {
  return std::make_unique<LaplacianTerm>(st, LaplacianTerm::SceneVertices);
}
std::unique_ptr<Term> groundAnchoring(const Settings& st) {
  return std::make_unique<LaplacianTerm>(st, LaplacianTerm::GroundPoints);
}
}  // namespace

// Every term with a constant part is in the objective (the report's energy, Gauss-Newton's
// backtracking, the Anderson safeguard); the active-set terms only in the safeguard.
const std::vector<TermRow>& termTable() {
  static const std::vector<TermRow> table = {
      {"laplacian", EnergyUse::Objective, sceneLaplacian},
      {"ground", EnergyUse::Objective, groundAnchoring},
      {"acceleration", EnergyUse::Objective, make<AccelerationTerm>},
      {"velocity", EnergyUse::Objective, make<VelocityTerm>},
      {"bone", EnergyUse::Objective, make<BoneTerm>},
      {"contact", EnergyUse::Objective, make<ContactTerm>},
      {"layout", EnergyUse::Objective, make<LayoutTerm>},
      {"approach", EnergyUse::Objective, make<ApproachTerm>},
      {"edit", EnergyUse::Objective, make<EditTerm>},
      {"capsule", EnergyUse::Safeguard, make<CapsuleTerm>},
      {"balance", EnergyUse::Safeguard, make<BalanceTerm>},
      {"rigShape", EnergyUse::Objective, make<RigShapeTerm>},
      {"propRigidity", EnergyUse::Objective, make<PropRigidityTerm>},
      {"propCollision", EnergyUse::Safeguard, make<PropCollisionTerm>},
      {"pin", EnergyUse::Objective, make<PinContactTerm>},
  };
  return table;
}

std::vector<NamedTerm> makeTerms(const Settings& settings) {
  std::vector<NamedTerm> terms;
  for (const TermRow& row : termTable()) terms.push_back({row.name, row.use, row.make(settings)});
  return terms;
}

}  // namespace duet
