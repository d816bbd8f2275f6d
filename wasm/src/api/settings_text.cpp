// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/settings_text.h"

#include <sstream>
#include <stdexcept>

#include "api/solver_codec.h"

namespace duet {

Settings parseSolverSettings(const std::string& text, int characters) {
  std::istringstream in(text);
  std::string line, rest;
  int cleanFootSkate = -1;
  while (std::getline(in, line)) {
    std::string l = line;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (l.rfind("cleanFootSkate=", 0) == 0) {
      const std::string v = l.substr(15);
      if (v != "0" && v != "1") throw std::invalid_argument("setting 'cleanFootSkate' must be 0 or 1");
      cleanFootSkate = v == "1";
      continue;
    }
    rest += line + '\n';
  }
  Settings st = parseSettings(rest, characters);
  if (cleanFootSkate >= 0) st.cleanFootSkate = cleanFootSkate == 1;
  return st;
}

Settings parseSolverSettings(const std::string& text, const SceneInput& scene) {
  const int bodies = int(scene.characters.size() - scene.props.size());
  Settings st = parseSolverSettings(text, bodies);
  for (const Prop& p : scene.props) {
    const bool scaled = !p.fixed && p.scaleWith >= 0 && p.scaleWith < bodies;
    st.scale.push_back(scaled ? st.scale[p.scaleWith] : 1.0);
    st.segmentScale.push_back({1.0, 1.0, 1.0, 1.0});
  }
  return st;
}

}  // namespace duet
