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
        std::vector<char> on(F, 0), slow(F, 0);
        for (int f = 0; f < F; f++) {
          const int a = std::max(0, f - 1), b = std::min(F - 1, f + 1);
          double d2 = 0;
          for (int c = 0; c < 3; c++) d2 += (P(b, v, c) - P(a, v, c)) * (P(b, v, c) - P(a, v, c));
          slow[f] = std::sqrt(d2) / (dt * (b - a)) <= o.speedLimit;
          on[f] = (P(f, v, 1) - minH <= o.heightTolerance) && slow[f];
        }
        // fill short gaps where the vertex only rose a little (never where it moved: a plant
        // holds the input's foot, so a frame in it must be still), then drop short phases
        for (int f = 0; f < F;) {
          if (on[f]) {
            f++;
            continue;
          }
          int g = f;
          while (g < F && !on[g]) g++;
          const bool still = std::all_of(slow.begin() + f, slow.begin() + g, [](char x) { return x != 0; });
          if (f > 0 && g < F && g - f <= maxGap && still) std::fill(on.begin() + f, on.begin() + g, 1);
          f = g;
        }
        // a phase ends where the vertex has left its first position by more than driftTolerance
        // (slow steady slides pass the speed test frame by frame), then short phases are dropped
        for (int f = 0; f < F;) {
          if (!on[f]) {
            f++;
            continue;
          }
          int g = f + 1;
          auto drift = [&](int k) {
            double d2 = 0;
            for (int c = 0; c < 3; c++) d2 += (P(k, v, c) - P(f, v, c)) * (P(k, v, c) - P(f, v, c));
            return std::sqrt(d2);
          };
          while (g < F && on[g] && drift(g) <= o.driftTolerance) g++;
          if (g - f >= minFrames) phases[v].emplace_back(f, g - 1);
          f = g;
        }
      }
    }
  }
  return phases;
}

}  // namespace duet
