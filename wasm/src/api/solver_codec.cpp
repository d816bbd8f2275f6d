// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/solver_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "api/byte_io.h"
#include "api/scene_sections.h"
#include "scene_layout.h"  // generated from core/solver/scene-codec.js (build/*/generated)
#include "solver/terms/term_table.h"

namespace duet {
namespace {

std::vector<double> numbers(const std::string& key, const std::string& value) {
  std::vector<double> out;
  std::stringstream ss(value);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !std::isfinite(v))
      throw std::invalid_argument("setting '" + key + "': '" + tok + "' is not a number");
    out.push_back(v);
  }
  return out;
}

int integer(const std::string& key, const std::string& value, int lo, int hi) {
  const auto v = numbers(key, value);
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < lo || v[0] > hi)
    throw std::invalid_argument("setting '" + key + "' must be a whole number from " + std::to_string(lo) + " to " +
                                std::to_string(hi));
  return int(v[0]);
}

double real(const std::string& key, const std::string& value, double lo, double hi) {
  const auto v = numbers(key, value);
  if (v.size() != 1 || v[0] < lo || v[0] > hi) throw std::invalid_argument("setting '" + key + "' is out of range");
  return v[0];
}

void json(std::ostringstream& o, const std::vector<IterationStats>& s) {
  o << '[';
  for (size_t i = 0; i < s.size(); i++) {
    o << (i ? "," : "") << "{\"iteration\":" << s[i].iteration << ",\"boneErrorPct\":" << s[i].boneErrorPct
      << ",\"energy\":";
    if (s[i].energy >= 0)
      o << s[i].energy;
    else
      o << "null";
    o << ",\"ms\":" << s[i].ms << ",\"activeCollisions\":" << s[i].activeCollisions
      << ",\"activeBalance\":" << s[i].activeBalance;
    if (!s[i].termEnergy.empty()) {  // per row of the term table, where the energy was computed
      o << ",\"termEnergy\":{";
      for (size_t k = 0; k < s[i].termEnergy.size(); k++)
        o << (k ? "," : "") << '"' << termTable()[k].name << "\":" << s[i].termEnergy[k];
      o << '}';
    }
    o << '}';
  }
  o << ']';
}

void json(std::ostringstream& o, const Metrics& m) {
  o << "{\"boneErrorPct\":" << m.boneErrorPct << ",\"boneErrorPctPerCharacter\":[";
  for (size_t i = 0; i < m.boneErrorPctPerCharacter.size(); i++) o << (i ? "," : "") << m.boneErrorPctPerCharacter[i];
  o << "],\"jointVelocityDiff\":" << m.jointVelocityDiff << ",\"jointVelocityUnit\":\"(m/s)^2\""
    << ",\"contactErrorMm\":" << m.contactErrorMm << ",\"contactPairs\":" << m.contactPairs
    << ",\"penetrationMaxMm\":" << m.penetrationMaxMm << ",\"penetrationFrames\":" << m.penetrationFrames
    << ",\"referencePenetrationMaxMm\":" << m.referencePenetrationMaxMm
    << ",\"referencePenetrationFrames\":" << m.referencePenetrationFrames << ",\"footSlideMm\":" << m.footSlideMm
    << ",\"footSlideMaxMm\":" << m.footSlideMaxMm << ",\"laplacianEnergy\":" << m.laplacianEnergy
    << ",\"boneErrorPctPerFrame\":[";
  for (size_t i = 0; i < m.boneErrorPctPerFrame.size(); i++) o << (i ? "," : "") << m.boneErrorPctPerFrame[i];
  o << "],\"boneErrorPctPerCharacterPerFrame\":[";
  for (size_t c = 0; c < m.boneErrorPctPerCharacterFrame.size(); c++) {
    o << (c ? "," : "") << '[';
    for (size_t f = 0; f < m.boneErrorPctPerCharacterFrame[c].size(); f++)
      o << (f ? "," : "") << m.boneErrorPctPerCharacterFrame[c][f];
    o << ']';
  }
  o << "]}";
}

namespace L = scene_layout;

#include "settings_table.inc"  // generated from core/solver/settings-schema.js (build/*/generated)

}  // namespace

SceneInput decodeScene(const uint8_t* bytes, size_t size) {
  Reader r{bytes, size};
  const bool v1 = size >= 8 && std::memcmp(bytes, "DUETSCN1", 8) == 0;
  if (!v1 && (size < 8 || std::memcmp(bytes, L::kMagic, 8) != 0))
    throw std::invalid_argument("not a Duet scene buffer (bad magic)");
  r.i = 8;
  SceneInput s;
  s.frames = r.get<int32_t>();
  s.vertices = r.get<int32_t>();
  const int C = r.get<int32_t>(), B = r.get<int32_t>();
  if (s.frames < 1 || s.vertices < 1 || C < 1 || B < 0 || s.frames > 1000000 || s.vertices > 100000 || C > 64)
    throw std::invalid_argument("scene header out of range");
  s.fps = r.get<double>();
  s.floorY = r.get<double>();
  const size_t np = size_t(s.frames) * s.vertices * 3;
  if (r.i + np * 8 > size) throw std::invalid_argument("scene data ends early (positions)");
  s.positions.resize(np);
  std::memcpy(s.positions.data(), bytes + r.i, np * 8);
  r.i += np * 8;
  for (int v = 0; v < s.vertices; v++) s.vertexCharacter.push_back(r.get<int32_t>());
  for (int b = 0; b < B; b++) {
    Bone bone;
    bone.a = r.get<int32_t>();
    bone.b = r.get<int32_t>();
    bone.character = r.get<int32_t>();
    bone.segment = r.get<int32_t>();
    bone.radius = r.get<double>();
    bone.mass = r.get<double>();
    if (!v1) bone.lengthScale = r.get<double>();
    s.bones.push_back(bone);
  }
  for (int c = 0; c < C; c++) {
    CharacterInfo ch;
    ch.root = r.get<int32_t>();
    const int feet = r.get<int32_t>();
    if (feet < 0 || feet > 8) throw std::invalid_argument("a character has an unreasonable number of feet");
    for (int k = 0; k < feet; k++) {
      Foot f;
      f.ankle = r.get<int32_t>();
      f.toe = r.get<int32_t>();
      ch.feet.push_back(f);
    }
    s.characters.push_back(ch);
  }
  // optional sections after the characters, each "TAG " + i32 byte length + its bytes
  while (r.i < size) {
    if (r.i + 8 > size) throw std::invalid_argument("scene buffer has trailing bytes");
    const std::string tag(reinterpret_cast<const char*>(bytes + r.i), 4);
    r.i += 4;
    const int32_t length = r.get<int32_t>();
    if (length < 0 || r.i + size_t(length) > size) throw std::invalid_argument("scene section " + tag + " ends early");
    const size_t end = r.i + size_t(length);
    if (!decodeSceneSection(tag, r, s))  // api/scene_sections.h: SCENE_SECTIONS' codec, generated
      throw std::invalid_argument("scene buffer has an unknown section '" + tag + "'");
    if (r.i != end) throw std::invalid_argument("scene section " + tag + " has the wrong length");
  }
  return s;
}

std::vector<uint8_t> encodeScene(const SceneInput& s) {
  std::vector<uint8_t> out(L::kMagic, L::kMagic + 8);
  put<int32_t>(out, s.frames);
  put<int32_t>(out, s.vertices);
  put<int32_t>(out, int32_t(s.characters.size()));
  put<int32_t>(out, int32_t(s.bones.size()));
  put<double>(out, s.fps);
  put<double>(out, s.floorY);
  for (double v : s.positions) put<double>(out, v);
  for (int c : s.vertexCharacter) put<int32_t>(out, c);
  for (const Bone& b : s.bones) {
    put<int32_t>(out, b.a);
    put<int32_t>(out, b.b);
    put<int32_t>(out, b.character);
    put<int32_t>(out, b.segment);
    put<double>(out, b.radius);
    put<double>(out, b.mass);
    put<double>(out, b.lengthScale);
  }
  for (const CharacterInfo& c : s.characters) {
    put<int32_t>(out, c.root);
    put<int32_t>(out, int32_t(c.feet.size()));
    for (const Foot& f : c.feet) {
      put<int32_t>(out, f.ankle);
      put<int32_t>(out, f.toe);
    }
  }
  encodeSceneSections(s, out);
  return out;
}

Settings parseSettings(const std::string& text, int characters) {
  Settings st;
  st.scale.assign(characters, 1.0);
  st.segmentScale.assign(characters, {1.0, 1.0, 1.0, 1.0});
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("setting line '" + line + "' has no '='");
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (applySchemaSetting(st, key, value)) {
      // a scalar setting of core/solver/settings-schema.js (settings_table.inc)
    } else if (key == "scale") {
      const auto v = numbers(key, value);
      if (int(v.size()) != characters)
        throw std::invalid_argument("setting 'scale' needs one value per character (" + std::to_string(characters) +
                                    ")");
      st.scale = v;
    } else if (key == "segmentScale") {  // c,spine,head,arms,legs
      const auto v = numbers(key, value);
      if (v.size() != 5 || v[0] < 0 || v[0] >= characters)
        throw std::invalid_argument("setting 'segmentScale' is character,spine,head,arms,legs");
      for (int k = 0; k < 4; k++) st.segmentScale[int(v[0])][k] = v[k + 1];
    } else if (key == "edit") {  // vertex,frame,x,y,z,fadeIn,fadeOut[,weight]
      const auto v = numbers(key, value);
      if (v.size() != 7 && v.size() != 8)
        throw std::invalid_argument("setting 'edit' is vertex,frame,x,y,z,fadeIn,fadeOut[,weight]");
      PositionEdit e;
      e.vertex = int(v[0]);
      e.frame = int(v[1]);
      e.target = {v[2], v[3], v[4]};
      e.fadeIn = std::max(0, int(v[5]));
      e.fadeOut = std::max(0, int(v[6]));
      if (v.size() == 8) e.weight = v[7];
      st.edits.push_back(e);
    } else if (key == "pin") {  // a,b,from,to,fadeIn,fadeOut[,weight[,distance]]
      const auto v = numbers(key, value);
      if (v.size() < 6 || v.size() > 8)
        throw std::invalid_argument("setting 'pin' is a,b,from,to,fadeIn,fadeOut[,weight[,distance]]");
      PinContact p;
      p.a = int(v[0]);
      p.b = int(v[1]);
      p.from = int(v[2]);
      p.to = int(v[3]);
      p.fadeIn = std::max(0, int(v[4]));
      p.fadeOut = std::max(0, int(v[5]));
      if (v.size() > 6) p.weight = v[6];
      if (v.size() > 7) p.distance = v[7];
      st.pins.push_back(p);
    } else {
      throw std::invalid_argument("unknown setting '" + key + "'");
    }
  }
  return st;
}

Settings parseSettings(const std::string& text, const SceneInput& scene) {
  const int bodies = int(scene.characters.size() - scene.props.size());
  Settings st = parseSettings(text, bodies);
  for (const Prop& p : scene.props) {
    const bool scaled = !p.fixed && p.scaleWith >= 0 && p.scaleWith < bodies;
    st.scale.push_back(scaled ? st.scale[p.scaleWith] : 1.0);
    st.segmentScale.push_back({1.0, 1.0, 1.0, 1.0});
  }
  return st;
}

std::string reportJson(const RetargetResult& r, const Metrics& m, const Metrics& naive, const Preprocessed& pre,
                       const Settings& st) {
  std::ostringstream o;
  o.precision(9);
  o << "{\"method\":\"" << (st.method == Method::SP ? "sp" : "mr") << "\",\"solver\":\""
    << (st.solver == Solver::GaussNewton ? "gn" : "lg") << "\",\"settings\":{";
  echoSettings(o, st);  // every scalar setting as the engine read it (the schema's keys)
  o << "},\"weights\":{";
  echoWeights(o, st);
  o << "},\"threads\":" << r.threads << ",\"cancelled\":" << (r.cancelled ? "true" : "false") << ",\"keyframes\":[";
  for (size_t i = 0; i < r.keyframes.size(); i++) o << (i ? "," : "") << r.keyframes[i];
  o << "],\"windows\":[";
  for (size_t i = 0; i < r.windows.size(); i++)
    o << (i ? "," : "") << '[' << r.windows[i].first << ',' << r.windows[i].second << ']';
  o << "],\"stats\":{\"sp\":";
  json(o, r.spStats);
  o << ",\"lv0\":";
  json(o, r.lv0Stats);
  o << ",\"lv1\":[";
  for (size_t i = 0; i < r.lv1Stats.size(); i++) {
    if (i) o << ',';
    json(o, r.lv1Stats[i]);
  }
  o << "]},\"timing\":{\"preprocessMs\":" << pre.milliseconds << ",\"keyframesMs\":" << r.keyframesMs
    << ",\"lv0Chunks\":" << r.lv0Chunks << ",\"lv0Ms\":" << r.lv0Ms << ",\"lv1Ms\":" << r.lv1Ms
    << ",\"spMs\":" << r.spMs << ",\"polishMs\":" << r.polishMs << ",\"separationMs\":" << r.separationMs
    << ",\"totalMs\":" << r.totalMs << "},\"polish\":{\"windowsAboveBar\":" << r.windowsAbovePolishBar
    << ",\"windowsPolished\":" << r.windowsPolished << "},\"separation\":{\"runs\":" << r.separationRuns
    << "},\"plants\":[";
  bool first = true;
  for (size_t v = 0; v < pre.plants.size(); v++)
    for (auto [a, b] : pre.plants[v]) {
      o << (first ? "" : ",") << '[' << v << ',' << a << ',' << b << ']';
      first = false;
    }
  o << "],\"meshEdgesPerFrame\":" << (pre.meshes.frames() ? pre.meshes.edgeCount(0) : 0) << ",\"metrics\":";
  json(o, m);
  o << ",\"naive\":";
  json(o, naive);
  o << '}';
  return o.str();
}

}  // namespace duet
