// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/frame_meshes.h"

namespace duet {

FrameMeshes::FrameMeshes(std::vector<std::vector<uint16_t>>& perFrame) {
  start_.assign(perFrame.size() + 1, 0);
  for (size_t f = 0; f < perFrame.size(); f++) start_[f + 1] = start_[f] + perFrame[f].size();
  ends_.reserve(start_.back());
  for (std::vector<uint16_t>& e : perFrame) {
    ends_.insert(ends_.end(), e.begin(), e.end());
    std::vector<uint16_t>().swap(e);
  }
}

std::vector<std::pair<int, int>> FrameMeshes::edges(int f) const {
  std::vector<std::pair<int, int>> out;
  out.reserve(size_t(edgeCount(f)));
  for (size_t e = start_[f]; e < start_[f + 1]; e += 2) out.emplace_back(ends_[e], ends_[e + 1]);
  return out;
}

}  // namespace duet
