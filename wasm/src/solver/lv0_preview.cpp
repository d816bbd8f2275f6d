// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/lv0_preview.h"

#include <algorithm>

namespace duet {

void hermiteSegment(const SceneInput& scene, const Targets& targets, const std::vector<int>& keys, int i,
                    const double* const keyPos[4], double* out) {
  const int K = int(keys.size()), V = scene.vertices;
  const size_t frameSize = size_t(V) * 3;
  const int k0 = keys[i], k1 = keys[i + 1];
  const int km = keys[std::max(0, i - 1)], kp = keys[std::min(K - 1, i + 2)];
  const double h = k1 - k0;
  // the displacement is from the naive retarget, as in the temporal terms: the in-between frames
  // start with the input's detail at the scaled size (from the input, they carried its unscaled
  // detail, and Lv1's few iterations kept much of it)
  const double* origin = targets.naive.data();
  auto disp = [&](int j, int k, size_t q) { return keyPos[j][q] - origin[k * frameSize + q]; };
  for (int f = k0 + 1; f < k1; f++) {
    const double a = double(f - k0) / h, a2 = a * a, a3 = a2 * a;
    const double h00 = 2 * a3 - 3 * a2 + 1, h10 = a3 - 2 * a2 + a, h01 = -2 * a3 + 3 * a2, h11 = a3 - a2;
    for (size_t q = 0; q < frameSize; q++) {
      const double m0 = (disp(2, k1, q) - disp(0, km, q)) / double(k1 - km);
      const double m1 = (disp(3, kp, q) - disp(1, k0, q)) / double(kp - k0);
      out[f * frameSize + q] =
          origin[f * frameSize + q] + h00 * disp(1, k0, q) + h10 * h * m0 + h01 * disp(2, k1, q) + h11 * h * m1;
    }
  }
  for (int f = k0 + 1; f < k1; f++)
    for (int v = 0; v < V; v++)
      if (targets.planted[size_t(f) * V + v])
        std::copy_n(&targets.plantTarget[(size_t(f) * V + v) * 3], 3, &out[(size_t(f) * V + v) * 3]);
}

}  // namespace duet
