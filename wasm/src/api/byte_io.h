// SPDX-License-Identifier: GPL-3.0-or-later
// Little-endian bytes in and out of the scene buffer (the WASM and x86 hosts are both little-endian,
// as the JS codec's DataView writes them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace duet {

// Reads values off a buffer in order; a read past the end is a truncated buffer.
struct Reader {
  const uint8_t* p;
  size_t n, i = 0;
  template <class T>
  T get() {
    if (i + sizeof(T) > n) throw std::invalid_argument("scene data ends early (truncated buffer)");
    T v;
    std::memcpy(&v, p + i, sizeof(T));
    i += sizeof(T);
    return v;
  }
};

template <class T>
void put(std::vector<uint8_t>& out, T v) {
  const auto* b = reinterpret_cast<const uint8_t*>(&v);
  out.insert(out.end(), b, b + sizeof(T));
}

}  // namespace duet
