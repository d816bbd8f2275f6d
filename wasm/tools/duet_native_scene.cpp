// duet-native scene / naive: the engine's scene codec and its naive retarget on files, for the tests
// that hold the JS and C++ sides to one layout (core/solver/scene-codec.js,
// tests/cross/scene-codec.test.js) and to one naive retarget (core/solver/naive-retarget.js,
// tests/cross/naive-retarget.test.js).
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   duet-native scene IN.bin OUT.bin
// Reads IN with decodeScene and writes encodeScene of what it read to OUT.
//   duet-native naive IN.bin SETTINGS.txt OUT.bin
// Writes naiveRetarget (solver/targets.h) of the scene at the settings to OUT: frames x vertices x 3
// f64, little-endian. Exit status: 0 ok, 1 bad input (the message on stderr), 2 usage.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "api/solver_codec.h"
#include "duet_native_io.h"
#include "solver/targets.h"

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

int duetNativeNaive(int argc, char** argv) {
  using namespace duet;
  if (argc != 4) {
    std::fprintf(stderr, "usage: duet-native naive IN.bin SETTINGS.txt OUT.bin\n");
    return 2;
  }
  try {
    const std::vector<uint8_t> bytes = tools::readBytes(argv[1]);
    const SceneInput scene = decodeScene(bytes.data(), bytes.size());
    const std::vector<uint8_t> text = tools::readBytes(argv[2]);
    const Settings st = parseSettings(std::string(text.begin(), text.end()), scene);
    const std::vector<double> out = naiveRetarget(scene, st);
    std::ofstream f(argv[3], std::ios::binary);
    f.write(reinterpret_cast<const char*>(out.data()), std::streamsize(out.size() * sizeof(double)));
    if (!f) throw std::invalid_argument(std::string("cannot write ") + argv[3]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet-native naive: %s\n", e.what());
    return 1;
  }
}
