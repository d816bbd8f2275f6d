// A run's report and its measures over re-solves: the naive retarget's measures are kept across
// runs at the same scales (solver/naive_measures.h) and made again under other scales, so a
// Retargeter's report of a result is always the one a fresh Retargeter makes of it.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <string>

#include "api/measured_report.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
// two characters, one planted, and a moving box (the props' measures have a naive entry too)
SceneInput sceneWithProp() {
  SceneInput s = fixture::twoCharacterScene(30);
  fixture::addBoxProp(
      s,
      [](int f) {
        return std::array<double, 3>{-0.24 + 0.01 * f, 0.79, -0.22};
      },
      {0.08, 0.08, 0.08}, false, 0.01);
  return s;
}

// the report's "naive" object: the naive retarget's motion measures
std::string naiveOf(const std::string& report) {
  const size_t at = report.find("\"naive\":");
  return at == std::string::npos ? std::string() : report.substr(at, report.find('}', at) - at);
}

// a report less its timing (a Retargeter's own preprocessing time is in it)
std::string untimed(const std::string& report) {
  const size_t at = report.find("\"timing\":{");
  return at == std::string::npos ? report : report.substr(0, at) + report.substr(report.find('}', at) + 1);
}

// a run's report, with its result and targets for another Retargeter's report of them
std::string reportOf(Retargeter& r, const Settings& st, RetargetResult& res, Targets& tg) {
  res = r.run(st, nullptr, nullptr, nullptr, &tg);
  return measuredReport(r, tg, st, res);
}
}  // namespace

TEST(MeasuredReport, KeepsTheNaiveMeasuresOnlyUnderTheirScales) {
  const SceneInput scene = sceneWithProp();
  Retargeter r(scene);
  Settings a;
  a.scale = {1.1, 0.9, 1.0};
  RetargetResult res;
  Targets tg;
  const std::string first = reportOf(r, a, res, tg);
  ASSERT_FALSE(naiveOf(first).empty());

  // the same scales with an edit: another result, the naive kept
  Settings edited = a;
  edited.edits.push_back({5, 13, {0.3, 1.5, 0.1}, 3, 3, 0.0});
  const std::string kept = reportOf(r, edited, res, tg);
  Retargeter fresh(scene);
  EXPECT_EQ(untimed(kept), untimed(measuredReport(fresh, tg, edited, res)));
  EXPECT_EQ(naiveOf(kept), naiveOf(first));

  // other scales: the naive measured again, as a fresh Retargeter measures it
  Settings b = a;
  b.scale = {1.25, 0.8, 1.0};
  const std::string other = reportOf(r, b, res, tg);
  Retargeter fresh2(scene);
  EXPECT_EQ(untimed(other), untimed(measuredReport(fresh2, tg, b, res)));
  EXPECT_NE(naiveOf(other), naiveOf(first));
}
