// duet-native: the native engine behind the `duet` CLI and the cross tests.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Usage:
//   duet-native version
//       prints duet_version() and duet_threads().
//   duet-native mesh-edges [--bin] [--time]
//       text mode (default): stdin holds numbers x0 y0 z0 x1 ... (any of ' ,[]\n' separate
//       them, so a JSON array of numbers works); prints {"n":N,"edges":[[i,j],...]}.
//       --bin: stdin is a stream of frames, each  uint32 n, then 3n float64 (little endian);
//       for each frame stdout gets  uint32 m, then 2m uint32 (the edges, i<j, sorted).
//       --time: prints "frames F, mean T ms/frame" to stderr at the end.
//   duet-native velocity SCENE.bin SETTINGS.txt [--top N]
//       where the joint velocity difference (eq. 6) of a solve comes from (duet_native_velocity.cpp).
//   duet-native support-polygon
//       stdin: numbers x0 y0 x1 y1 ...; prints {"polygon":[[x,y],...]} (CCW).
// Exit status: 0 ok, 1 bad input, 2 usage.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "api/duet_c_api.h"
#include "mesh/interaction_mesh.h"

namespace {

std::vector<double> readNumbers(std::istream& in) {
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : text)
    if (c == ',' || c == '[' || c == ']' || c == '{' || c == '}' || c == ':' || c == '"') c = ' ';
  std::istringstream ss(text);
  std::vector<double> v;
  std::string tok;
  while (ss >> tok) {
    char* end = nullptr;
    double d = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() && *end == '\0') v.push_back(d);
  }
  return v;
}

bool readExact(void* dst, size_t bytes) { return std::fread(dst, 1, bytes, stdin) == bytes; }

int meshEdgesBinary(bool timing) {
  std::vector<double> xyz;
  std::vector<uint32_t> out;
  double totalMs = 0;
  long frames = 0;
  uint32_t n = 0;
  while (readExact(&n, 4)) {
    xyz.resize(size_t(n) * 3);
    if (n > 0 && !readExact(xyz.data(), xyz.size() * sizeof(double))) {
      std::fprintf(stderr, "duet-native: truncated frame %ld\n", frames);
      return 1;
    }
    auto t0 = std::chrono::steady_clock::now();
    std::vector<std::pair<int, int>> edges;
    try {
      edges = duet::interactionMeshEdges(xyz.data(), int(n));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "duet-native: frame %ld: %s\n", frames, e.what());
      return 1;
    }
    totalMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++frames;
    out.resize(1 + 2 * edges.size());
    out[0] = uint32_t(edges.size());
    for (size_t k = 0; k < edges.size(); ++k) {
      out[1 + 2 * k] = uint32_t(edges[k].first);
      out[2 + 2 * k] = uint32_t(edges[k].second);
    }
    std::fwrite(out.data(), sizeof(uint32_t), out.size(), stdout);
  }
  std::fflush(stdout);
  if (timing) std::fprintf(stderr, "frames %ld, mean %.4f ms/frame\n", frames, frames ? totalMs / frames : 0.0);
  return 0;
}

int meshEdgesText() {
  std::vector<double> v = readNumbers(std::cin);
  if (v.size() % 3 != 0) {
    std::fprintf(stderr, "duet-native: %zu numbers is not a multiple of 3\n", v.size());
    return 1;
  }
  int n = int(v.size() / 3);
  std::vector<std::pair<int, int>> edges;
  try {
    edges = duet::interactionMeshEdges(v.data(), n);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet-native: %s\n", e.what());
    return 1;
  }
  std::printf("{\"n\":%d,\"edges\":[", n);
  for (size_t k = 0; k < edges.size(); ++k) std::printf("%s[%d,%d]", k ? "," : "", edges[k].first, edges[k].second);
  std::printf("]}\n");
  return 0;
}

int supportPolygonText() {
  std::vector<double> v = readNumbers(std::cin);
  if (v.size() % 2 != 0) {
    std::fprintf(stderr, "duet-native: %zu numbers is not a multiple of 2\n", v.size());
    return 1;
  }
  int n = int(v.size() / 2);
  std::vector<double> out(v.size() + 2);
  int h = duet_support_polygon(v.data(), n, out.data(), n + 1);
  if (h < 0) {
    std::fprintf(stderr, "duet-native: invalid input\n");
    return 1;
  }
  std::printf("{\"polygon\":[");
  for (int k = 0; k < h; ++k) std::printf("%s[%.17g,%.17g]", k ? "," : "", out[2 * k], out[2 * k + 1]);
  std::printf("]}\n");
  return 0;
}

}  // namespace

int duetNativeSolve(int argc, char** argv);      // duet_native_solve.cpp
int duetNativeKeyframes(int argc, char** argv);  // duet_native_solve.cpp
int duetNativeVelocity(int argc, char** argv);   // duet_native_velocity.cpp
int duetNativeScene(int argc, char** argv);      // duet_native_scene.cpp
int duetNativeNaive(int argc, char** argv);      // duet_native_scene.cpp

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  if (argc < 2) {
    std::fprintf(stderr, "usage: duet-native version | mesh-edges [--bin] [--time] | support-polygon\n");
    return 2;
  }
  std::string cmd = argv[1];
  if (cmd == "solve") return duetNativeSolve(argc - 1, argv + 1);
  if (cmd == "keyframes") return duetNativeKeyframes(argc - 1, argv + 1);
  if (cmd == "velocity") return duetNativeVelocity(argc - 1, argv + 1);
  if (cmd == "scene") return duetNativeScene(argc - 1, argv + 1);
  if (cmd == "naive") return duetNativeNaive(argc - 1, argv + 1);
  bool bin = false, timing = false;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--bin"))
      bin = true;
    else if (!std::strcmp(argv[i], "--time"))
      timing = true;
    else {
      std::fprintf(stderr, "duet-native: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (cmd == "version") {
    std::printf("%s\nthreads %d\n", duet_version(), duet_threads());
    return 0;
  }
  if (cmd == "mesh-edges") return bin ? meshEdgesBinary(timing) : meshEdgesText();
  if (cmd == "support-polygon") return supportPolygonText();
  std::fprintf(stderr, "duet-native: unknown command %s\n", cmd.c_str());
  return 2;
}
