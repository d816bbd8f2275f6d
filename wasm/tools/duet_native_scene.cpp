// duet-native scene: the engine's scene codec on a file, for the test that holds the JS and C++
// codecs to one layout (core/solver/scene-codec.js, tests/cross/scene-codec.test.js).
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   duet-native scene IN.bin OUT.bin
// Reads IN with decodeScene and writes encodeScene of what it read to OUT. Exit status: 0 ok,
// 1 bad input (the decoder's message on stderr), 2 usage.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "api/solver_codec.h"
#include "duet_native_io.h"

int duetNativeScene(int argc, char** argv) {
  using namespace duet;
  if (argc != 3) {
    std::fprintf(stderr, "usage: duet-native scene IN.bin OUT.bin\n");
    return 2;
  }
  try {
    const std::vector<uint8_t> bytes = tools::readBytes(argv[1]);
    const std::vector<uint8_t> out = encodeScene(decodeScene(bytes.data(), bytes.size()));
    std::ofstream f(argv[2], std::ios::binary);
    f.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size()));
    if (!f) throw std::invalid_argument(std::string("cannot write ") + argv[2]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet-native scene: %s\n", e.what());
    return 1;
  }
}
