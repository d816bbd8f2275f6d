// Duet solver - Lv0 over a long take in chunks of keyframes. One spacetime problem over
// thousands of keyframes is banded (linear in time) but holds a dense block triple per
// keyframe, and nothing can be shown until all of it is solved. A chunk is a run of
// consecutive keyframes solved as its own Lv0 problem with `overlap` keyframes of context on
// each side (solved, then dropped: their neighbour chunk owns them), so its result near its
// borders sees the motion beyond them; memory is bounded by the chunks in flight, the chunk
// under the playhead is solved first, and chunks are solved in parallel. A take with at most
// chunkKeys + 2 overlap keyframes is one chunk: Lv0 exactly as one problem.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

namespace duet {

struct Lv0Chunk {
  int first = 0, last = 0;        // key indices solved (inclusive)
  int ownFirst = 0, ownLast = 0;  // key indices kept (inclusive)
};

// Chunks of keyCount keys, each owning about chunkKeys of them (evenly spread), in key order.
std::vector<Lv0Chunk> lv0Chunks(int keyCount, int chunkKeys, int overlap);

}  // namespace duet
