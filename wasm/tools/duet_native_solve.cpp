// duet-native solve: the native engine of the `duet retarget` CLI and the benchmarks.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   duet-native solve SCENE.bin SETTINGS.txt [OUT_POSITIONS.bin] [--repeat N] [--quiet] [--measures-ms]
// SCENE.bin: the scene buffer (api/solver_codec.h), SETTINGS.txt: key=value lines. Prints the
// report JSON on stdout; writes the solved positions (f64, frames*vertices*3) when asked.
// Progress lines go to stderr. --repeat N runs the solve N times (benchmarks: the report's
// timing is the fastest run). --measures-ms prints the wall time of what follows the solve (the
// measures and the report: not in the report's timing, which they would follow) on stderr as
// "measures MS", then times them again as the next solve of the scene
// would pay them ("measures-again MS": the reference's part kept, the targets the run's). Exit status: 0 ok, 1 bad
// input, 2 usage.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "api/measured_report.h"
#include "api/solver_codec.h"
#include "duet_native_io.h"
#include "solver/keyframes.h"
#include "solver/retarget.h"
#include "solver/targets.h"

int duetNativeSolve(int argc, char** argv) {
  using namespace duet;
  std::vector<std::string> args;
  int repeat = 1;
  bool quiet = false, measuresMs = false;
  for (int i = 1; i < argc; i++) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--quiet"))
      quiet = true;
    else if (!std::strcmp(argv[i], "--measures-ms"))
      measuresMs = true;
    else
      args.push_back(argv[i]);
  }
  if (args.size() < 2) {
    std::fprintf(stderr,
                 "usage: duet-native solve SCENE.bin SETTINGS.txt [OUT.bin] [--repeat N] [--quiet] [--measures-ms]\n");
    return 2;
  }
  try {
    const std::vector<uint8_t> bytes = tools::readBytes(args[0]);
    const std::string text = tools::readFile(args[1]);
    SceneInput scene = decodeScene(bytes.data(), bytes.size());
    const Settings st = parseSettings(text, scene);
    ProgressFn progress = [&](const Progress& p) {
      if (!quiet) std::fprintf(stderr, "progress %s %d/%d\n", p.stage.c_str(), p.done, p.total);
    };
    Retargeter r(std::move(scene), st.groundPoints, progress, st.threads);  // preprocessing on the solve's threads
    RetargetResult best;
    Targets tg;  // the first run's, for the measures (every run of the same settings makes the same)
    for (int k = 0; k < repeat; k++) {
      RetargetResult res = r.run(st, k == 0 ? progress : ProgressFn(), nullptr, nullptr, k == 0 ? &tg : nullptr);
      if (k == 0 || res.totalMs < best.totalMs) best = std::move(res);
    }
    auto msSince = [](auto t0) {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    const auto t0 = std::chrono::steady_clock::now();
    auto measured = [&]() { return measuredReport(r, tg, st, best); };
    const std::string full = measured();
    if (measuresMs) {
      std::fprintf(stderr, "measures %.3f\n", msSince(t0));
      const auto t1 = std::chrono::steady_clock::now();
      measured();  // as the next solve of the scene pays them: the reference's part kept, the targets its own
      std::fprintf(stderr, "measures-again %.3f\n", msSince(t1));
    }
    std::cout << full << std::endl;
    if (args.size() >= 3) {
      std::ofstream out(args[2], std::ios::binary);
      out.write(reinterpret_cast<const char*>(best.positions.data()),
                std::streamsize(best.positions.size() * sizeof(double)));
      if (!out) throw std::runtime_error("cannot write " + args[2]);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet-native solve: %s\n", e.what());
    return 1;
  }
}

// duet-native keyframes SCENE.bin fd|cs COUNT[,COUNT...]: the reconstruction error (eq. 4, m^2)
// of each keyframe count, as JSON lines {"method","count","keyframes","error","ms"}.
int duetNativeKeyframes(int argc, char** argv) {
  using namespace duet;
  if (argc < 4) {
    std::fprintf(stderr, "usage: duet-native keyframes SCENE.bin fd|cs COUNT[,COUNT...]\n");
    return 2;
  }
  try {
    const std::vector<uint8_t> bytes = tools::readBytes(argv[1]);
    const SceneInput s = decodeScene(bytes.data(), bytes.size());
    const std::string method = argv[2];
    if (method != "fd" && method != "cs") throw std::invalid_argument("method must be fd or cs");
    std::string counts = argv[3];
    size_t start = 0;
    while (start <= counts.size()) {
      size_t end = counts.find(',', start);
      if (end == std::string::npos) end = counts.size();
      const int n = std::atoi(counts.substr(start, end - start).c_str());
      const auto t0 = std::chrono::steady_clock::now();
      const auto keys = method == "fd" ? frameDecimation(s.positions.data(), s.frames, s.vertices, n, s.frames)
                                       : curveSimplification(s.positions.data(), s.frames, s.vertices, n, s.frames);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("{\"method\":\"%s\",\"count\":%d,\"keyframes\":%zu,\"error\":%.9g,\"ms\":%.3f}\n", method.c_str(), n,
                  keys.size(), reconstructionError(s.positions.data(), s.frames, s.vertices, keys), ms);
      start = end + 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet-native keyframes: %s\n", e.what());
    return 1;
  }
}
