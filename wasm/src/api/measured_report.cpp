// Duet - a run's report with its measures. See measured_report.h.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/measured_report.h"

#include <atomic>
#include <vector>

#include "api/solver_codec.h"
#include "solver/fidelity.h"
#include "solver/metrics.h"
#include "solver/parallel_tasks.h"
#include "solver/prop_metrics.h"

namespace duet {

std::string measuredReport(Retargeter& r, const Targets& tg, const Settings& st, const RetargetResult& res) {
  const SceneInput& s = r.scene();
  const Preprocessed& pre = r.preprocessed();
  const ReferenceMeasures& ref = r.referenceMeasures();  // made (on a scene's first run) before the tasks read it
  std::vector<Metrics> metrics;
  Fidelity fidelity;
  PropReport props;
  // the longest first: on two threads the other two follow each other beside it
  forEachTask(3, res.threads, [&](int task, const std::atomic<bool>&) {
    if (task == 0) metrics = measureMotions(s, pre, tg, ref, {res.positions.data(), tg.naive.data()});
    if (task == 1) fidelity = measureFidelity(s, pre, tg, st, res);
    if (task == 2) props = measurePropReport(s, pre, tg, res.positions.data(), &r.inputBalance());
    return true;
  });
  return withPropMeasures(withFidelity(reportJson(res, metrics[0], metrics[1], pre, st), fidelity), s, props);
}

}  // namespace duet
