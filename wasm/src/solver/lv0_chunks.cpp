// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/lv0_chunks.h"

#include <algorithm>

namespace duet {

std::vector<Lv0Chunk> lv0Chunks(int keyCount, int chunkKeys, int overlap) {
  std::vector<Lv0Chunk> chunks;
  if (keyCount <= 0) return chunks;
  chunkKeys = std::max(1, chunkKeys);
  overlap = std::max(0, overlap);
  if (keyCount <= chunkKeys + 2 * overlap) {
    chunks.push_back({0, keyCount - 1, 0, keyCount - 1});
    return chunks;
  }
  const int count = (keyCount + chunkKeys - 1) / chunkKeys;
  for (int c = 0; c < count; c++) {
    const int own0 = int((long long)c * keyCount / count), own1 = int((long long)(c + 1) * keyCount / count) - 1;
    chunks.push_back({std::max(0, own0 - overlap), std::min(keyCount - 1, own1 + overlap), own0, own1});
  }
  return chunks;
}

}  // namespace duet
