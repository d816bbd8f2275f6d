// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/scene_sections.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace duet {
namespace {

[[noreturn]] void refuse(const char* tag, const char* field, const std::string& why) {
  throw std::invalid_argument(std::string("scene section ") + tag + ": " + field + " " + why);
}

// The checks and limits SCENE_SECTIONS names (core/solver/scene-codec.js): each returns the value it passes.
int32_t inRange(int32_t v, int32_t lo, int32_t hi, const char* tag, const char* field) {
  if (v < lo || v > hi)
    refuse(tag, field, "is " + std::to_string(v) + ", not within " + std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}
void sameCount(int32_t v, size_t n, const char* tag, const char* field) {
  if (v < 0 || size_t(v) != n)
    refuse(tag, field, "is " + std::to_string(v) + ", not the scene's " + std::to_string(n));
}
int32_t checkVertex(const SceneInput& s, int32_t v, const char* tag, const char* field) {
  if (v < 0 || v >= s.vertices) refuse(tag, field, "names a vertex out of range");
  return v;
}
int32_t checkCharacter(const SceneInput& s, int32_t c, const char* tag, const char* field) {
  if (c < 0 || c >= int32_t(s.characters.size())) refuse(tag, field, "names a character out of range");
  return c;
}
int32_t checkSegment(const SceneInput&, int32_t k, const char* tag, const char* field) {
  if (k < 0 || k >= kSegmentCount) refuse(tag, field, "is not a segment");
  return k;
}
double checkRadius(const SceneInput&, double r, const char* tag, const char* field) {
  if (!(r >= 0 && r < 10)) refuse(tag, field, "has a radius out of range");
  return r;
}
// CRAD: the capture's own radius where it is set, else the radius
double captureRadiusOrRadius(const Bone& b) { return b.captureRadius < 0 ? b.radius : b.captureRadius; }

// "TAG" and a length to fill in: -> where the length goes
size_t beginSection(std::vector<uint8_t>& out, const char* tag) {
  out.insert(out.end(), tag, tag + 4);
  put<int32_t>(out, 0);
  return out.size() - 4;
}
void endSection(std::vector<uint8_t>& out, size_t at) {
  const int32_t length = int32_t(out.size() - at - 4);
  std::memcpy(out.data() + at, &length, 4);
}

}  // namespace

#include "scene_sections.inc"  // generated from core/solver/scene-codec.js SCENE_SECTIONS (build/*/generated)

}  // namespace duet
