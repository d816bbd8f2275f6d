// Duet solver - every frame's interaction mesh, kept for the whole take in one flat arena.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Why: issue #14's 10-minute take (18,000 frames) in a browser tab. Each frame's Laplacian
// operator kept as three vectors (row starts, neighbours as int, weights as double) held about
// 12 bytes per row entry, two entries per edge, plus three allocations: some 200 MB on that take,
// a fifth of the tab's budget, for operators a problem reads only while it is solved. Here a
// frame's edges are two uint16 each (4 bytes an edge), and its operator is made again from them
// and the reference positions when a problem or a measure needs it (frameLaplacian in
// preprocess.h): the same function on the same inputs, so the weights are bit-identical.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace duet {

class FrameMeshes {
 public:
  // The most mesh vertices an edge's uint16 ends can name.
  static constexpr int kMaxVertices = 65535;

  FrameMeshes() = default;
  // perFrame[f]: frame f's edges as ends a0 b0 a1 b1 ... (the mesh's order); moved into the
  // arena and emptied as they go.
  explicit FrameMeshes(std::vector<std::vector<uint16_t>>& perFrame);

  int frames() const { return start_.empty() ? 0 : int(start_.size() - 1); }
  int edgeCount(int f) const { return int((start_[f + 1] - start_[f]) / 2); }
  // frame f's edges (i < j, the mesh's order), and as uint16 ends a0 b0 a1 b1 ...
  std::vector<std::pair<int, int>> edges(int f) const;
  const uint16_t* ends(int f) const { return ends_.data() + start_[f]; }
  size_t bytes() const { return start_.size() * sizeof(size_t) + ends_.size() * sizeof(uint16_t); }

 private:
  std::vector<size_t> start_;  // frames + 1 offsets into ends_
  std::vector<uint16_t> ends_;
};

}  // namespace duet
