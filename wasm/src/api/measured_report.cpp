// Duet - a run's report with its measures. See measured_report.h.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/measured_report.h"

#include <atomic>
#include <utility>
#include <vector>

#include "api/solver_codec.h"
#include "solver/fidelity.h"
#include "solver/metrics.h"
#include "solver/naive_measures.h"
#include "solver/parallel_tasks.h"
#include "solver/prop_metrics.h"

namespace duet {

std::string measuredReport(Retargeter& r, const Targets& tg, const Settings& st, const RetargetResult& res) {
  const SceneInput& s = r.scene();
  const Preprocessed& pre = r.preprocessed();
  const ReferenceMeasures& ref = r.referenceMeasures();  // made (on a scene's first run) before the tasks read it
  NaiveMeasures& naive = r.naiveMeasures();
  const bool naiveKnown = naive.madeUnder(st, tg);  // a re-solve at the same scales
  std::vector<const double*> motions = {res.positions.data()};
  if (!naiveKnown) motions.push_back(tg.naive.data());
  std::vector<Metrics> metrics;
  Fidelity fidelity;
  PropReport props;
  // the longest first: on two threads the other two follow each other beside it
  forEachTask(3, res.threads, [&](int task, const std::atomic<bool>&) {
    if (task == 0) metrics = measureMotions(s, pre, tg, ref, motions);
    if (task == 1) fidelity = measureFidelity(s, pre, tg, st, res);
    if (task == 2) props = measurePropReport(s, pre, tg, res.positions.data(), &r.inputBalance(), !naiveKnown);
    return true;
  });
  // each motion's measures are its own (summed in their own order): the kept ones are the same
  if (naiveKnown) {
    metrics.push_back(naive.metrics);
    if (!s.props.empty()) props.props.push_back(naive.props.front());
    props.balance.insert(props.balance.begin() + 1, naive.balance);
  } else {
    std::vector<PropMetrics> naiveProps;
    if (!s.props.empty()) naiveProps.push_back(props.props[1]);
    naive.keep(st, tg, metrics[1], props.balance[1], std::move(naiveProps));
  }
  return withPropMeasures(withFidelity(reportJson(res, metrics[0], metrics[1], pre, st), fidelity), s, props);
}

}  // namespace duet
