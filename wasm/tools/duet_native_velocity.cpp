// duet-native velocity: where the joint velocity difference (eq. 6) of a solve comes from.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   duet-native velocity SCENE.bin SETTINGS.txt [--top N]
// Solves as `solve` does, then splits eq. 6, E = 1/(F V) sum_{i>=1, v} |v_i - vref_i|^2 in
// (m/s)^2, into additive shares (each printed as its part of E, so the shares sum to E):
//   - naive / solver-added: with u = v - vnaive, n = vnaive - vref, |v - vref|^2 = |n|^2 +
//     (|u|^2 + 2 u.n); |n|^2 is inherent in the scaling (the naive retarget's), the rest is
//     what the solve adds on top of it;
//   - per character, per vertex (the top N), per frame (the top N);
//   - per class of the (frame i-1, i, vertex) term: planted at both ends, a plant boundary (one
//     end planted), the approach band (within 0.15 s of a plant), other contact vertices,
//     the rest; and for MR whether the step touches a keyframe (Lv1 window border).
// Prints text for people, not a stable format.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "api/solver_codec.h"
#include "duet_native_io.h"
#include "solver/metrics.h"
#include "solver/retarget.h"
#include "solver/targets.h"

namespace {

struct Share {
  double total = 0, naive = 0;  // sums of |v - vref|^2 and |vnaive - vref|^2
  long terms = 0;
  void add(double e, double n) {
    total += e;
    naive += n;
    terms++;
  }
};

void printShare(const char* label, const Share& s, double norm) {
  std::printf("  %-34s %9.5f  naive %9.5f  added %9.5f  (%ld terms)\n", label, s.total * norm, s.naive * norm,
              (s.total - s.naive) * norm, s.terms);
}

}  // namespace

int duetNativeVelocity(int argc, char** argv) {
  using namespace duet;
  int top = 12;
  std::vector<std::string> args;
  for (int i = 1; i < argc; i++) {
    if (!std::strcmp(argv[i], "--top") && i + 1 < argc)
      top = std::atoi(argv[++i]);
    else
      args.push_back(argv[i]);
  }
  if (args.size() < 2) {
    std::fprintf(stderr, "usage: duet-native velocity SCENE.bin SETTINGS.txt [--top N]\n");
    return 2;
  }
  try {
    const std::vector<uint8_t> bytes = tools::readBytes(args[0]);
    const std::string text = tools::readFile(args[1]);
    SceneInput scene = decodeScene(bytes.data(), bytes.size());
    const Settings st = parseSettings(text, scene);
    Retargeter r(std::move(scene), st.groundPoints);
    const RetargetResult res = r.run(st);
    const SceneInput& s = r.scene();
    const Preprocessed& pre = r.preprocessed();
    const Targets tg = makeTargets(s, pre, st);
    const Metrics m = measure(s, pre, tg, res.positions.data());
    const Metrics mn = measure(s, pre, tg, tg.naive.data());
    const int F = s.frames, V = s.vertices;
    const double fps = s.fps;
    const double norm = 1.0 / (double(F) * V);  // eq. 6's normalisation (metrics.cpp)
    auto P = [&](const double* x, int f, int v, int c) { return x[(size_t(f) * V + v) * 3 + c]; };

    // per vertex role
    std::vector<int> contact(V, 0);
    for (const CharacterInfo& ch : s.characters)
      for (const Foot& ft : ch.feet)
        for (int v : {ft.ankle, ft.toe})
          if (v >= 0) contact[v] = 1;
    const int K = std::max(1, int(std::lround(fps * 0.15)));
    std::vector<char> band(size_t(F) * V, 0);  // within K frames of a plant phase, not planted
    for (int v = 0; v < V; v++)
      for (auto [a, b] : pre.plants[v])
        for (int f = std::max(0, a - K); f <= std::min(F - 1, b + K); f++)
          if (!tg.planted[size_t(f) * V + v]) band[size_t(f) * V + v] = 1;
    std::vector<char> key(F, 0);
    for (int k : res.keyframes) key[k] = 1;
    const bool mr = st.method == Method::MR;

    Share all, cross;
    std::vector<Share> perChar(s.characters.size()), perVertex(V), perFrame(F);
    std::map<std::string, Share> perClass;
    double uu = 0, un = 0;
    for (int f = 1; f < F; f++) {
      for (int v = 0; v < V; v++) {
        double e = 0, n = 0, u2 = 0, udn = 0;
        for (int c = 0; c < 3; c++) {
          const double dv = fps * (P(res.positions.data(), f, v, c) - P(res.positions.data(), f - 1, v, c));
          const double dn = fps * (P(tg.naive.data(), f, v, c) - P(tg.naive.data(), f - 1, v, c));
          const double dr =
              fps * (s.positions[(size_t(f) * V + v) * 3 + c] - s.positions[(size_t(f - 1) * V + v) * 3 + c]);
          e += (dv - dr) * (dv - dr);
          n += (dn - dr) * (dn - dr);
          u2 += (dv - dn) * (dv - dn);
          udn += (dv - dn) * (dn - dr);
        }
        uu += u2;
        un += 2 * udn;
        all.add(e, n);
        perChar[s.vertexCharacter[v]].add(e, n);
        perVertex[v].add(e, n);
        perFrame[f].add(e, n);
        const bool p0 = tg.planted[size_t(f - 1) * V + v], p1 = tg.planted[size_t(f) * V + v];
        std::string cls = p0 && p1     ? "planted both ends"
                          : (p0 || p1) ? "plant boundary (one end planted)"
                          : (band[size_t(f - 1) * V + v] || band[size_t(f) * V + v]) ? "approach band (0.15 s)"
                          : contact[v]                                               ? "contact vertex, free"
                                                                                     : "other vertices";
        perClass[cls].add(e, n);
        if (mr) perClass[key[f - 1] || key[f] ? "MR: step touches a keyframe" : "MR: step inside a window"].add(e, n);
      }
    }
    // per character and step: the share of the body's common velocity error (its mean over the
    // character's vertices, a whole-body drift) and of the rest (limbs relative to the body)
    std::vector<double> common(s.characters.size(), 0.0), commonNaive(s.characters.size(), 0.0);
    for (int f = 1; f < F; f++) {
      for (size_t ch = 0; ch < s.characters.size(); ch++) {
        double mean[3] = {0, 0, 0}, meanN[3] = {0, 0, 0};
        int n = 0;
        for (int v = 0; v < V; v++) {
          if (s.vertexCharacter[v] != int(ch)) continue;
          n++;
          for (int c = 0; c < 3; c++) {
            const double dr =
                fps * (s.positions[(size_t(f) * V + v) * 3 + c] - s.positions[(size_t(f - 1) * V + v) * 3 + c]);
            mean[c] += fps * (P(res.positions.data(), f, v, c) - P(res.positions.data(), f - 1, v, c)) - dr;
            meanN[c] += fps * (P(tg.naive.data(), f, v, c) - P(tg.naive.data(), f - 1, v, c)) - dr;
          }
        }
        for (int c = 0; c < 3; c++) {
          common[ch] += mean[c] * mean[c] / n;
          commonNaive[ch] += meanN[c] * meanN[c] / n;
        }
      }
    }
    std::printf("eq. 6 %.5f (m/s)^2 (metrics %.5f), naive %.5f; |v-vnaive|^2 %.5f, 2 (v-vnaive).(vnaive-vref) %.5f\n",
                all.total * norm, m.jointVelocityDiff, mn.jointVelocityDiff, uu * norm, un * norm);
    std::printf("bone %.3f %%, contact %.2f mm (naive %.2f), slide max %.2f mm, penetration %.2f mm, %d keyframes\n",
                m.boneErrorPct, m.contactErrorMm, mn.contactErrorMm, m.footSlideMaxMm, m.penetrationMaxMm,
                int(res.keyframes.size()));
    std::printf("per class (share of eq. 6):\n");
    for (const auto& [label, sh] : perClass) printShare(label.c_str(), sh, norm);
    std::printf("per character:\n");
    for (size_t c = 0; c < perChar.size(); c++)
      printShare(("character " + std::to_string(c)).c_str(), perChar[c], norm);
    for (size_t c = 0; c < perChar.size(); c++)
      std::printf("  character %zu whole-body drift %9.5f  naive %9.5f; relative motion %9.5f  naive %9.5f\n", c,
                  common[c] * norm, commonNaive[c] * norm, (perChar[c].total - common[c]) * norm,
                  (perChar[c].naive - commonNaive[c]) * norm);
    std::vector<int> order(V);
    for (int v = 0; v < V; v++) order[v] = v;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return perVertex[a].total > perVertex[b].total; });
    std::printf("top vertices:\n");
    for (int k = 0; k < std::min(top, V); k++) {
      const int v = order[k];
      printShare(("vertex " + std::to_string(v) + (contact[v] ? " (contact)" : "")).c_str(), perVertex[v], norm);
    }
    std::vector<int> frames;
    for (int f = 1; f < F; f++) frames.push_back(f);
    std::sort(frames.begin(), frames.end(), [&](int a, int b) { return perFrame[a].total > perFrame[b].total; });
    std::printf("top frame steps (i-1 -> i):\n");
    for (int k = 0; k < std::min<int>(top, int(frames.size())); k++) {
      const int f = frames[k];
      printShare(("step " + std::to_string(f) + (mr && (key[f - 1] || key[f]) ? " (keyframe)" : "")).c_str(),
                 perFrame[f], norm);
    }
    std::printf("per-frame series (x1000, share of eq. 6): ");
    for (int f = 1; f < F; f++) std::printf("%s%.1f", f > 1 ? " " : "", 1000 * perFrame[f].total * norm);
    // whole-body displacement from the reference (mean over a character's vertices), cm
    for (size_t ch = 0; ch < s.characters.size(); ch++) {
      for (const double* x : {res.positions.data(), tg.naive.data()}) {
        for (int c = 0; c < 3; c++) {
          std::printf("\nchar %zu %s body displacement %c (cm):", ch, x == tg.naive.data() ? "naive " : "solved",
                      "xyz"[c]);
          for (int f = 0; f < F; f++) {
            double d = 0;
            int n = 0;
            for (int v = 0; v < V; v++)
              if (s.vertexCharacter[v] == int(ch)) {
                d += P(x, f, v, c) - s.positions[(size_t(f) * V + v) * 3 + c];
                n++;
              }
            std::printf(" %.1f", 100 * d / n);
          }
        }
      }
    }
    std::printf("\nplants:");
    for (int v = 0; v < V; v++)
      for (auto [a, b] : pre.plants[v]) std::printf(" v%d[%d,%d]", v, a, b);
    std::printf("\nkeyframes:");
    for (int k : res.keyframes) std::printf(" %d", k);
    std::printf("\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "duet-native velocity: %s\n", e.what());
    return 1;
  }
}
