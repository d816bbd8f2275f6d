// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/foot_plants.h"

#include <algorithm>
#include <cmath>

namespace duet {

std::vector<std::vector<std::pair<int, int>>> detectPlants(const SceneInput& s, const PlantDetection& o) {
  std::vector<std::vector<std::pair<int, int>>> phases(s.vertices);
  const int F = s.frames, V = s.vertices;
  const double dt = 1.0 / s.fps;
  const int minFrames = std::max(2, int(std::lround(o.minSeconds * s.fps)));
  const int maxGap = std::max(1, int(std::lround(o.maxGapSeconds * s.fps)));
  auto P = [&](int f, int v, int c) { return s.positions[(size_t(f) * V + v) * 3 + c]; };
  for (const CharacterInfo& ch : s.characters) {
    for (const Foot& foot : ch.feet) {
      for (int v : {foot.ankle, foot.toe}) {
        if (v < 0 || F < 3) continue;
        double minH = 1e30;
        for (int f = 0; f < F; f++) minH = std::min(minH, P(f, v, 1));
        std::vector<char> on(F, 0);
        for (int f = 0; f < F; f++) {
          const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
          double d2 = 0;
          for (int c = 0; c < 3; c++) d2 += (P(b, v, c) - P(a, v, c)) * (P(b, v, c) - P(a, v, c));
          const double speed = std::sqrt(d2) / (dt * (b - a));
          on[f] = (P(f, v, 1) - minH <= o.heightTolerance) && speed <= o.speedLimit;
        }
        // fill short gaps, then drop short phases
        for (int f = 0; f < F;) {
          if (on[f]) {
            f++;
            continue;
          }
          int g = f;
          while (g < F && !on[g]) g++;
          if (f > 0 && g < F && g - f <= maxGap) std::fill(on.begin() + f, on.begin() + g, 1);
          f = g;
        }
        for (int f = 0; f < F;) {
          if (!on[f]) {
            f++;
            continue;
          }
          int g = f;
          while (g < F && on[g]) g++;
          if (g - f >= minFrames) phases[v].emplace_back(f, g - 1);
          f = g;
        }
      }
    }
  }
  return phases;
}

}  // namespace duet
