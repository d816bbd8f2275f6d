// A procedural two-character scene for the solver's tests: two simple skeletons facing each
// other, swaying, one reaching a hand to the other's shoulder, feet on the floor.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "solver/types.h"

namespace duet::fixture {

// Vertex layout per character (15 vertices): 0 hips, 1 spine, 2 chest, 3 head, 4 head top,
// 5 l.shoulder, 6 l.elbow, 7 l.hand, 8 r.shoulder, 9 r.elbow, 10 r.hand,
// 11 l.knee, 12 l.ankle, 13 r.knee, 14 r.ankle  (+ toes: 15 l.toe, 16 r.toe) = 17
inline SceneInput twoCharacterScene(int frames = 60, double fps = 30.0) {
  constexpr int P = 17;
  SceneInput s;
  s.frames = frames;
  s.vertices = 2 * P;
  s.fps = fps;
  s.positions.assign(size_t(frames) * s.vertices * 3, 0.0);
  for (int c = 0; c < 2; c++) {
    const int o = c * P;
    for (int v = 0; v < P; v++) s.vertexCharacter.push_back(c);
    auto bone = [&](int a, int b, int seg, double r, double mass) {
      s.bones.push_back({o + a, o + b, c, seg, r, mass});
    };
    bone(0, 1, kSpine, 0.12, 0.2);
    bone(1, 2, kSpine, 0.13, 0.25);
    bone(2, 3, kHead, 0.06, 0.02);
    bone(3, 4, kHead, 0.1, 0.06);
    bone(2, 5, kArms, 0.05, 0.01);
    bone(5, 6, kArms, 0.05, 0.03);
    bone(6, 7, kArms, 0.04, 0.02);
    bone(2, 8, kArms, 0.05, 0.01);
    bone(8, 9, kArms, 0.05, 0.03);
    bone(9, 10, kArms, 0.04, 0.02);
    bone(0, 11, kLegs, 0.07, 0.1);
    bone(11, 12, kLegs, 0.05, 0.05);
    bone(12, 15, kLegs, 0.04, 0.015);
    bone(0, 13, kLegs, 0.07, 0.1);
    bone(13, 14, kLegs, 0.05, 0.05);
    bone(14, 16, kLegs, 0.04, 0.015);
    CharacterInfo ch;
    ch.root = o;
    ch.feet = {{o + 12, o + 15}, {o + 14, o + 16}};
    s.characters.push_back(ch);
  }
  for (int f = 0; f < frames; f++) {
    const double t = f / fps;
    for (int c = 0; c < 2; c++) {
      const double dir = c == 0 ? 1.0 : -1.0;  // A faces +z, B faces -z
      const double z0 = c == 0 ? -0.3 : 0.3;
      const double sway = 0.04 * std::sin(2.0 * t + c);
      double* p = &s.positions[(size_t(f) * s.vertices + c * P) * 3];
      auto set = [&](int v, double x, double y, double z) {
        p[3 * v] = x + sway;
        p[3 * v + 1] = y;
        p[3 * v + 2] = z0 + dir * z;
      };
      set(0, 0, 0.95, 0);
      set(1, 0, 1.2, 0.0);
      set(2, 0, 1.42, 0.02);
      set(3, 0, 1.55, 0.02);
      set(4, 0, 1.72, 0.02);
      set(5, 0.18, 1.42, 0.02);
      set(8, -0.18, 1.42, 0.02);
      // left arm reaches forward toward the partner, its hand rising and falling
      const double reach = 0.5 + 0.1 * std::sin(3.0 * t);
      set(6, 0.22, 1.25, 0.2 * reach + 0.05);
      set(7, 0.2, 1.3 + 0.05 * std::sin(3.0 * t), 0.28 + 0.15 * reach);
      set(9, -0.22, 1.15, 0.05);
      set(10, -0.22, 0.9, 0.08);
      set(11, 0.1, 0.5, 0.04);
      set(12, 0.1, 0.08, 0.0);
      set(15, 0.1, 0.02, 0.14);
      set(13, -0.1, 0.5, 0.04);
      set(14, -0.1, 0.08, 0.0);
      set(16, -0.1, 0.02, 0.14);
      // feet do not sway: they are planted
      for (int v : {12, 14, 15, 16}) p[3 * v] -= sway;
    }
  }
  return s;
}

// Appends a box prop (a new character, 8 corners then the 6 face centres; Prop, types.h) with
// centre c(f) and half extents h, turning by `turn` radians per frame about y (0: still).
template <class Centre>
inline void addBoxProp(SceneInput& s, Centre c, std::array<double, 3> h, bool fixed, double turn = 0.0) {
  std::vector<std::array<double, 3>> local;
  for (int k = 0; k < 8; k++) local.push_back({k & 1 ? h[0] : -h[0], k & 2 ? h[1] : -h[1], k & 4 ? h[2] : -h[2]});
  for (int a = 0; a < 3; a++)
    for (double side : {-1.0, 1.0}) {
      std::array<double, 3> q{0, 0, 0};
      q[a] = side * h[a];
      local.push_back(q);
    }
  const int V0 = s.vertices, n = int(local.size()), C = int(s.characters.size());
  std::vector<double> pos(size_t(s.frames) * (V0 + n) * 3);
  for (int f = 0; f < s.frames; f++) {
    std::copy_n(&s.positions[size_t(f) * V0 * 3], V0 * 3, &pos[size_t(f) * (V0 + n) * 3]);
    const std::array<double, 3> o = c(f);
    const double a = turn * f, cs = std::cos(a), sn = std::sin(a);
    for (int k = 0; k < n; k++) {
      double* p = &pos[(size_t(f) * (V0 + n) + V0 + k) * 3];
      p[0] = o[0] + cs * local[k][0] + sn * local[k][2];
      p[1] = o[1] + local[k][1];
      p[2] = o[2] - sn * local[k][0] + cs * local[k][2];
    }
  }
  s.positions = std::move(pos);
  s.vertices = V0 + n;
  Prop prop;
  prop.character = C;
  prop.fixed = fixed;
  for (int k = 0; k < n; k++) {
    s.vertexCharacter.push_back(C);
    prop.points.push_back(V0 + k);
  }
  CharacterInfo ch;
  ch.root = V0;
  s.characters.push_back(ch);
  s.props.push_back(prop);
}

}  // namespace duet::fixture
