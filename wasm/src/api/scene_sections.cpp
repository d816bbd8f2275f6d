// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/scene_sections.h"

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

#include "scene_layout.h"  // generated from core/solver/scene-codec.js (build/*/generated)

namespace duet {

namespace L = scene_layout;

// Section RSHP, the target rigs' rigid shapes (types.h ShapeCluster), in the order and limits of
// SCENE_SECTIONS (core/solver/scene-codec.js; scene_layout.h has the field order).
void decodeShapeClusters(Reader& r, SceneInput& s) {
  const int n = r.get<int32_t>();
  if (n < L::kShapesClusterCountMin || n > L::kShapesClusterCountMax)
    throw std::invalid_argument("scene section RSHP: cluster count out of range");
  const auto vertex = [&](int v) {
    if (v < 0 || v >= s.vertices) throw std::invalid_argument("scene section RSHP: a vertex out of range");
    return v;
  };
  for (int k = 0; k < n; k++) {
    ShapeCluster c;
    c.character = r.get<int32_t>();
    c.root = vertex(r.get<int32_t>());
    const int points = r.get<int32_t>();
    if (c.character < 0 || c.character >= int(s.characters.size()) || points < L::kShapesPointCountMin ||
        points > L::kShapesPointCountMax)
      throw std::invalid_argument("scene section RSHP: a cluster's character or point count out of range");
    for (int i = 0; i < points; i++) {
      ShapePoint p;
      p.vertex = vertex(r.get<int32_t>());
      p.segment = r.get<int32_t>();
      for (double& x : p.offset) x = r.get<double>();
      if (p.segment < 0 || p.segment >= kSegmentCount) throw std::invalid_argument("scene section RSHP: bad segment");
      c.points.push_back(p);
    }
    s.shapeClusters.push_back(std::move(c));
  }
}

void encodeShapeClusters(const SceneInput& s, std::vector<uint8_t>& out) {
  for (char ch : std::string(L::kShapesTag)) out.push_back(uint8_t(ch));
  const size_t lengthAt = out.size();
  put<int32_t>(out, 0);
  put<int32_t>(out, int32_t(s.shapeClusters.size()));
  for (const ShapeCluster& c : s.shapeClusters) {
    put<int32_t>(out, c.character);
    put<int32_t>(out, c.root);
    put<int32_t>(out, int32_t(c.points.size()));
    for (const ShapePoint& p : c.points) {
      put<int32_t>(out, p.vertex);
      put<int32_t>(out, p.segment);
      for (double x : p.offset) put<double>(out, x);
    }
  }
  const int32_t length = int32_t(out.size() - lengthAt - 4);
  std::memcpy(out.data() + lengthAt, &length, 4);
}

// Section "CRAD", the capture's own capsule radii (Bone::captureRadius): i32 bones; f64 radius
// per bone (metres). Written where a rig's skin changed some radius; without it each is radius.
void decodeCaptureRadii(Reader& r, SceneInput& s) {
  if (r.get<int32_t>() != int32_t(s.bones.size()))
    throw std::invalid_argument("scene section CRAD: not one radius per bone");
  for (Bone& b : s.bones) {
    b.captureRadius = r.get<double>();
    if (!(b.captureRadius >= 0 && b.captureRadius < 10))
      throw std::invalid_argument("scene section CRAD: a radius out of range");
  }
}

void encodeCaptureRadii(const SceneInput& s, std::vector<uint8_t>& out) {
  for (char ch : std::string(L::kCaptureRadiiTag)) out.push_back(uint8_t(ch));
  put<int32_t>(out, int32_t(4 + 8 * s.bones.size()));
  put<int32_t>(out, int32_t(s.bones.size()));
  for (const Bone& b : s.bones) put<double>(out, b.captureRadius < 0 ? b.radius : b.captureRadius);
}

// Section PROP, the props (Prop, types.h), in the order and limits of SCENE_SECTIONS: per prop its
// sample vertices, then its hull as planes a.s <= b (f64 a_x, a_y, a_z, b each).
void decodeProps(Reader& r, SceneInput& s) {
  const int count = r.get<int32_t>();
  if (count < L::kPropsPropCountMin || count > L::kPropsPropCountMax)
    throw std::invalid_argument("the scene has an unreasonable number of props");
  for (int k = 0; k < count; k++) {
    Prop p;
    p.character = r.get<int32_t>();
    p.fixed = r.get<int32_t>() != 0;
    p.scaleWith = r.get<int32_t>();
    const int n = r.get<int32_t>();
    if (n < L::kPropsPointCountMin || n > L::kPropsPointCountMax)
      throw std::invalid_argument("a prop needs " + std::to_string(L::kPropsPointCountMin) + " to " +
                                  std::to_string(L::kPropsPointCountMax) + " sample points");
    for (int i = 0; i < n; i++) p.points.push_back(r.get<int32_t>());
    const int planes = r.get<int32_t>();
    if (planes < L::kPropsPlaneCountMin || planes > L::kPropsPlaneCountMax)
      throw std::invalid_argument("a prop's hull has an unreasonable number of planes");
    for (int j = 0; j < planes; j++) {
      std::array<double, 4> plane;
      for (double& x : plane) x = r.get<double>();
      p.hull.push_back(plane);
    }
    s.props.push_back(std::move(p));
  }
}

void encodeProps(const SceneInput& s, std::vector<uint8_t>& out) {
  for (char ch : std::string(L::kPropsTag)) out.push_back(uint8_t(ch));
  const size_t lengthAt = out.size();
  put<int32_t>(out, 0);
  put<int32_t>(out, int32_t(s.props.size()));
  for (const Prop& p : s.props) {
    put<int32_t>(out, p.character);
    put<int32_t>(out, p.fixed ? 1 : 0);
    put<int32_t>(out, p.scaleWith);
    put<int32_t>(out, int32_t(p.points.size()));
    for (int v : p.points) put<int32_t>(out, v);
    put<int32_t>(out, int32_t(p.hull.size()));
    for (const std::array<double, 4>& plane : p.hull)
      for (double x : plane) put<double>(out, x);
  }
  const int32_t length = int32_t(out.size() - lengthAt - 4);
  std::memcpy(out.data() + lengthAt, &length, 4);
}
}  // namespace duet
