// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/naive_measures.h"

#include <utility>

namespace duet {

bool NaiveMeasures::madeUnder(const Settings& st, const Targets& tg) const {
  return known_ && scale_ == st.scale && segmentScale_ == st.segmentScale && boneLength_ == tg.boneLength &&
         boneRadius_ == tg.boneRadius && vertexScale_ == tg.vertexScale && contactScale_ == tg.contactScale &&
         planted_ == tg.planted;
}

void NaiveMeasures::keep(const Settings& st, const Targets& tg, const Metrics& m, const BalanceMetrics& b,
                         std::vector<PropMetrics> p) {
  metrics = m;
  balance = b;
  props = std::move(p);
  scale_ = st.scale;
  segmentScale_ = st.segmentScale;
  boneLength_ = tg.boneLength;
  boneRadius_ = tg.boneRadius;
  vertexScale_ = tg.vertexScale;
  contactScale_ = tg.contactScale;
  planted_ = tg.planted;
  known_ = true;
}

}  // namespace duet
