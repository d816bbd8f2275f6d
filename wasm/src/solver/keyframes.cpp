// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/keyframes.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <tuple>

namespace duet {
namespace {

// Error of reconstructing frames (k0, k1) exclusive by interpolating k0 and k1.
double segmentError(const double* p, int V, int k0, int k1) {
  double e = 0;
  const double* a = p + size_t(k0) * V * 3;
  const double* b = p + size_t(k1) * V * 3;
  for (int f = k0 + 1; f < k1; f++) {
    const double t = double(f - k0) / double(k1 - k0);
    const double* o = p + size_t(f) * V * 3;
    for (int i = 0; i < 3 * V; i++) {
      const double d = a[i] + t * (b[i] - a[i]) - o[i];
      e += d * d;
    }
  }
  return e;
}

// Frame of largest squared deviation inside (k0, k1), and that deviation.
std::pair<int, double> largestDeviation(const double* p, int V, int k0, int k1) {
  int best = -1;
  double worst = -1;
  const double* a = p + size_t(k0) * V * 3;
  const double* b = p + size_t(k1) * V * 3;
  for (int f = k0 + 1; f < k1; f++) {
    const double t = double(f - k0) / double(k1 - k0);
    const double* o = p + size_t(f) * V * 3;
    double e = 0;
    for (int i = 0; i < 3 * V; i++) {
      const double d = a[i] + t * (b[i] - a[i]) - o[i];
      e += d * d;
    }
    if (e > worst) {
      worst = e;
      best = f;
    }
  }
  return {best, worst};
}

}  // namespace

double reconstructionError(const double* positions, int frames, int vertices, const std::vector<int>& keys) {
  double e = 0;
  for (size_t i = 0; i + 1 < keys.size(); i++) e += segmentError(positions, vertices, keys[i], keys[i + 1]);
  (void)frames;
  return e;
}

std::vector<int> frameDecimation(const double* p, int frames, int V, int count, int maxGap) {
  if (frames <= 2) {
    std::vector<int> all;
    for (int f = 0; f < frames; f++) all.push_back(f);
    return all;
  }
  maxGap = std::max(maxGap, 1);
  std::vector<int> prev(frames), next(frames), version(frames, 0);
  std::vector<char> alive(frames, 1);
  for (int f = 0; f < frames; f++) {
    prev[f] = f - 1;
    next[f] = f + 1;
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  auto cost = [&](int f) {
    const int a = prev[f], b = next[f];
    if (b - a > maxGap) return inf;
    return segmentError(p, V, a, b) - segmentError(p, V, a, f) - segmentError(p, V, f, b);
  };
  using Item = std::tuple<double, int, int>;  // cost, frame, version; ties broken by frame
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int f = 1; f < frames - 1; f++) heap.emplace(cost(f), f, 0);
  int alive_count = frames;
  const int target = std::max(count, 2);
  while (alive_count > target && !heap.empty()) {
    auto [c, f, ver] = heap.top();
    heap.pop();
    if (!alive[f] || ver != version[f]) continue;
    if (c == inf) break;  // every remaining removal would open a gap wider than maxGap
    alive[f] = 0;
    alive_count--;
    const int a = prev[f], b = next[f];
    next[a] = b;
    prev[b] = a;
    for (int g : {a, b}) {
      if (g <= 0 || g >= frames - 1) continue;
      heap.emplace(cost(g), g, ++version[g]);
    }
  }
  std::vector<int> keys;
  for (int f = 0; f < frames; f++)
    if (alive[f]) keys.push_back(f);
  return keys;
}

std::vector<int> curveSimplification(const double* p, int frames, int V, int count, int maxGap) {
  std::vector<int> keys;
  if (frames <= 2) {
    for (int f = 0; f < frames; f++) keys.push_back(f);
    return keys;
  }
  maxGap = std::max(maxGap, 1);
  keys = {0, frames - 1};
  // Segments ranked by: too wide first (must split), then by largest deviation.
  using Item = std::tuple<int, double, int, int, int>;  // mustSplit, deviation, -k0, k0, k1
  std::priority_queue<Item> heap;
  auto push = [&](int k0, int k1) {
    if (k1 - k0 < 2) return;
    auto [f, dev] = largestDeviation(p, V, k0, k1);
    (void)f;
    heap.emplace(k1 - k0 > maxGap ? 1 : 0, dev, -k0, k0, k1);
  };
  push(0, frames - 1);
  const int target = count > 0 ? count : 2;
  while (!heap.empty()) {
    auto [must, dev, neg, k0, k1] = heap.top();
    (void)neg;
    (void)dev;
    if (!must && int(keys.size()) >= target) break;
    heap.pop();
    const int f = largestDeviation(p, V, k0, k1).first;
    keys.push_back(f);
    push(k0, f);
    push(f, k1);
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace duet
