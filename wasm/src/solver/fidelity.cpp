// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/fidelity.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace duet {
namespace {

const double* at(const double* p, int V, int f, int v) { return p + (size_t(f) * V + v) * 3; }

double dist(const double* a, const double* b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// A motion read by frame, vertex and coordinate: the measures below read the solved motion, the
// naive retarget and the keyframe interpolation through it, computing what they need as they
// sum (a long take's frames x vertices arrays are 24 MB each: three of them were the peak of the
// solver worker's memory after a run). A template, so the reads inline as array reads did.
auto stored(const double* p, int V) {
  return [p, V](int f, int v, int c) { return p[(size_t(f) * V + v) * 3 + c]; };
}

// hf(x) at frame f, vertex v, coordinate c (see the header)
template <class Motion>
double highFrequencyAt(const Motion& p, int F, int half, int f, int v, int c) {
  const int h = std::min({half, f, F - 1 - f});
  double m = 0;
  for (int g = f - h; g <= f + h; g++) m += p(g, v, c);
  return p(f, v, c) - m / (2 * h + 1);
}

// kept(X) of the result X, of N itself and (interp non-null) of the interpolation I against N (see
// the header) in one pass: hf(N) once for the three. Each error and the norm sum over frames,
// vertices, coordinates in that order; N's own error (hf(N) - hf(N))^2 is kept, as it says what a
// non-finite N makes of the measure.
template <class MotionX, class MotionI, class MotionN>
void measureDetailKept(const MotionX& x, const MotionI* interp, const MotionN& n, int F, int V, double fps,
                       Fidelity& out) {
  const int half = std::max(1, int(std::lround(0.5 * kDetailSeconds * fps)));
  double errX = 0, errN = 0, errI = 0, norm = 0;
  for (int f = 0; f < F; f++)
    for (int v = 0; v < V; v++)
      for (int c = 0; c < 3; c++) {
        const double hfN = highFrequencyAt(n, F, half, f, v, c), hfX = highFrequencyAt(x, F, half, f, v, c);
        errX += (hfX - hfN) * (hfX - hfN);
        errN += (hfN - hfN) * (hfN - hfN);
        norm += hfN * hfN;
        if (!interp) continue;
        const double hfI = highFrequencyAt(*interp, F, half, f, v, c);
        errI += (hfI - hfN) * (hfI - hfN);
      }
  auto kept = [norm](double err) { return norm > 0 ? 1.0 - std::sqrt(err / norm) : 1.0; };
  out.detailKept = kept(errX);
  out.detailKeptNaive = kept(errN);
  if (interp) out.detailKeptInterpolation = kept(errI);
}

// J_f (see the header), m/s^2 per frame
double accelerationJump(const double* p, int V, int f, double fps) {
  auto acc = [&](int g, int v, int c) {
    return at(p, V, g + 1, v)[c] - 2 * at(p, V, g, v)[c] + at(p, V, g - 1, v)[c];
  };
  double sum = 0;
  for (int v = 0; v < V; v++) {
    double in = 0, out = 0;
    for (int c = 0; c < 3; c++) {
      const double a0 = acc(f - 1, v, c), a1 = acc(f, v, c), a2 = acc(f + 1, v, c);
      in += (a1 - a0) * (a1 - a0);
      out += (a2 - a1) * (a2 - a1);
    }
    sum += 0.5 * (std::sqrt(in) + std::sqrt(out)) * fps * fps;
  }
  return sum / V;
}

// mean J over window borders / mean J inside windows; -1 when either set is empty
double borderRatioOf(const double* p, int F, int V, double fps, const std::vector<std::pair<int, int>>& windows,
                     int* borders) {
  double border = 0, inside = 0;
  int nb = 0, ni = 0;
  for (size_t w = 0; w < windows.size(); w++) {
    const auto [k0, k1] = windows[w];
    for (int f = k0 + 2; f <= k1 - 2; f++) {
      inside += accelerationJump(p, V, f, fps);
      ni++;
    }
    if (w + 1 < windows.size() && windows[w + 1].first == k1 && k1 >= 2 && k1 + 2 < F) {
      border += accelerationJump(p, V, k1, fps);
      nb++;
    }
  }
  if (borders) *borders = nb;
  return nb && ni && inside > 0 ? (border / nb) / (inside / ni) : -1;
}

}  // namespace

bool isIdentity(const Settings& st) {
  for (double s : st.scale)
    if (s != 1.0) return false;
  for (const auto& seg : st.segmentScale)
    for (double s : seg)
      if (s != 1.0) return false;
  return st.edits.empty();
}

Fidelity measureFidelity(const SceneInput& s, const Preprocessed& pre, const Targets& tg, const Settings& st,
                         const RetargetResult& res) {
  Fidelity out;
  const int F = s.frames, V = s.vertices;
  const double* ref = s.positions.data();
  const double* x = res.positions.data();
  out.identity = isIdentity(st);
  if (out.identity) {
    double sum = 0;
    for (int f = 0; f < F; f++) {
      for (int v = 0; v < V; v++) {
        const double d = dist(at(x, V, f, v), at(ref, V, f, v));
        out.identityMaxMm = std::max(out.identityMaxMm, 1000 * d);
        sum += 1000 * d;
      }
    }
    out.identityMeanMm = sum / (double(F) * V);
  }
  // the input's own feet inside their plants
  double slide = 0, speed = 0;
  int speedFrames = 0;
  for (int v = 0; v < V; v++) {
    for (auto [a, b] : pre.plants[v]) {
      double worst = 0;
      for (int f = a; f <= b; f++) {
        const double* p = at(ref, V, f, v);
        const double* p0 = at(ref, V, a, v);
        worst = std::max(worst, std::hypot(p[0] - p0[0], p[2] - p0[2]));
        const int f0 = std::max(0, f - 1), f1 = std::min(F - 1, f + 1);
        const double sp = f1 > f0 ? dist(at(ref, V, f1, v), at(ref, V, f0, v)) * s.fps / (f1 - f0) : 0;
        speed += sp;
        speedFrames++;
        out.plantSpeedMax = std::max(out.plantSpeedMax, sp);
      }
      slide += worst;
      out.inputFootSlideMaxMm = std::max(out.inputFootSlideMaxMm, 1000 * worst);
      out.plantPhases++;
    }
  }
  out.inputFootSlideMm = out.plantPhases ? 1000 * slide / out.plantPhases : 0;
  out.plantSpeedMean = speedFrames ? speed / speedFrames : 0;
  // detail against the naive retarget
  const auto naive = stored(tg.naive.data(), V);
  const bool mr = st.method == Method::MR && res.keyframes.size() >= 2 && res.positions.size() == s.positions.size();
  // the keyframes' postures linearly in between: frame f reads keyframes k0[f], k1[f] at share a[f]
  std::vector<int> k0(F, -1), k1(F, -1);
  std::vector<double> a(F, 0.0);
  for (size_t i = 0; mr && i + 1 < res.keyframes.size(); i++)
    for (int f = res.keyframes[i] + 1; f < res.keyframes[i + 1]; f++) {
      k0[f] = res.keyframes[i], k1[f] = res.keyframes[i + 1];
      a[f] = double(f - k0[f]) / double(k1[f] - k0[f]);
    }
  const auto interp = [&](int f, int v, int c) {
    const size_t q = size_t(v) * 3 + c, n = size_t(V) * 3;
    if (k0[f] < 0) return x[f * n + q];
    return (1 - a[f]) * x[k0[f] * n + q] + a[f] * x[k1[f] * n + q];
  };
  measureDetailKept(stored(x, V), mr ? &interp : nullptr, naive, F, V, s.fps, out);
  if (mr) {
    out.borderRatio = borderRatioOf(x, F, V, s.fps, res.windows, &out.borders);
    out.referenceBorderRatio = borderRatioOf(ref, F, V, s.fps, res.windows, nullptr);
  }
  return out;
}

std::string withFidelity(const std::string& report, const Fidelity& m) {
  std::ostringstream o;
  o.precision(9);
  auto opt = [&](double v) -> std::ostringstream& {
    if (v < 0)
      o << "null";
    else
      o << v;
    return o;
  };
  o << ",\"fidelity\":{\"identity\":" << (m.identity ? "true" : "false") << ",\"identityMaxMm\":";
  opt(m.identity ? m.identityMaxMm : -1) << ",\"identityMeanMm\":";
  opt(m.identity ? m.identityMeanMm : -1)
      << ",\"plantPhases\":" << m.plantPhases << ",\"inputFootSlideMm\":" << m.inputFootSlideMm
      << ",\"inputFootSlideMaxMm\":" << m.inputFootSlideMaxMm << ",\"plantReferenceSpeedMean\":" << m.plantSpeedMean
      << ",\"plantReferenceSpeedMax\":" << m.plantSpeedMax << ",\"speedUnit\":\"m/s\",\"detailKept\":" << m.detailKept
      << ",\"detailKeptNaive\":" << m.detailKeptNaive << ",\"detailKeptInterpolation\":";
  opt(m.detailKeptInterpolation) << ",\"detailWindowSeconds\":" << kDetailSeconds << ",\"borders\":" << m.borders
                                 << ",\"borderAccelerationRatio\":";
  opt(m.borderRatio) << ",\"referenceBorderAccelerationRatio\":";
  opt(m.referenceBorderRatio) << '}';
  const size_t close = report.find_last_of('}');
  if (close == std::string::npos) return report;
  return report.substr(0, close) + o.str() + report.substr(close);
}

}  // namespace duet
