// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/capsules.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace duet {

// Ericson, Real-Time Collision Detection, 5.1.9, with clamping of both parameters.
SegmentClosest closestSegmentPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    const Eigen::Vector3d& d) {
  const Eigen::Vector3d d1 = b - a, d2 = d - c, r = a - c;
  const double A = d1.squaredNorm(), E = d2.squaredNorm(), F = d2.dot(r);
  constexpr double eps = 1e-14;
  double s = 0, t = 0;
  if (A <= eps && E <= eps) {
    s = t = 0;
  } else if (A <= eps) {
    s = 0;
    t = std::clamp(F / E, 0.0, 1.0);
  } else {
    const double C = d1.dot(r);
    if (E <= eps) {
      t = 0;
      s = std::clamp(-C / A, 0.0, 1.0);
    } else {
      const double B = d1.dot(d2);
      const double denom = A * E - B * B;
      s = denom > eps ? std::clamp((B * F - C * E) / denom, 0.0, 1.0) : 0.0;
      t = (B * s + F) / E;
      if (t < 0) {
        t = 0;
        s = std::clamp(-C / A, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((B - C) / A, 0.0, 1.0);
      }
    }
  }
  SegmentClosest out;
  out.u = s;
  out.v = t;
  out.distance = ((a + s * d1) - (c + t * d2)).norm();
  return out;
}

void capsuleBoxes(const std::vector<Bone>& bones, const double* frame, const std::vector<double>& radius,
                  std::vector<Eigen::Array3d>& lo, std::vector<Eigen::Array3d>& hi) {
  lo.resize(bones.size());
  hi.resize(bones.size());
  for (size_t i = 0; i < bones.size(); i++) {
    const Eigen::Vector3d a(frame + 3 * bones[i].a), c(frame + 3 * bones[i].b);
    lo[i] = a.cwiseMin(c).array() - radius[i];
    hi[i] = a.cwiseMax(c).array() + radius[i];
  }
}

std::vector<int> pairIndex(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> index(size_t(n) * n, -1);
  for (size_t k = 0; k < pairs.size(); k++) {
    const auto [i, j] = pairs[k];
    index[size_t(i) * n + j] = index[size_t(j) * n + i] = int(k);
  }
  return index;
}

void overlappingBoxPairs(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                         const std::vector<int>& pairOf, std::vector<int>& pairs, std::vector<int>& order) {
  const int n = int(lo.size());
  bool sortable = true;
  for (int i = 0; i < n; i++) sortable &= lo[i].allFinite() && hi[i].allFinite() && !(lo[i] > hi[i]).any();
  if (!sortable) {
    for (int i = 0; i < n; i++)
      for (int j = i + 1; j < n; j++) {
        const int pair = pairOf[size_t(i) * n + j];
        if (pair >= 0 && boxesOverlap(lo[i], hi[i], lo[j], hi[j])) pairs.push_back(pair);
      }
    return;
  }
  // the axis along which the boxes overlap least (their summed extent over the span of their
  // bounds): two people side by side overlap along one axis and are apart along another
  int axis = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 3; c++) {
    double extent = 0, first = lo[0][c], last = hi[0][c];
    for (int i = 0; i < n; i++) {
      extent += hi[i][c] - lo[i][c];
      first = std::min(first, lo[i][c]);
      last = std::max(last, hi[i][c]);
    }
    const double crowding = extent / std::max(last - first, 1e-12);
    if (crowding < best) best = crowding, axis = c;
  }
  if (int(order.size()) != n) {
    order.resize(n);
    std::iota(order.begin(), order.end(), 0);
  }
  for (int a = 1; a < n; a++) {  // insertion sort: few moves from the last frame's order
    const int i = order[a];
    int b = a;
    for (; b > 0 && lo[order[b - 1]][axis] > lo[i][axis]; b--) order[b] = order[b - 1];
    order[b] = i;
  }
  for (int a = 0; a < n; a++) {
    const int i = order[a];
    for (int b = a + 1; b < n; b++) {
      const int j = order[b];
      if (lo[j][axis] > hi[i][axis]) break;  // and every later box starts further along
      const int pair = pairOf[size_t(i) * n + j];
      if (pair >= 0 && boxesOverlap(lo[i], hi[i], lo[j], hi[j])) pairs.push_back(pair);
    }
  }
}

void BoxPairCache::overlapping(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                               const std::vector<int>& pairOf, const std::vector<std::pair<int, int>>& pairBones,
                               std::vector<int>& pairs, std::vector<int>& order) {
  const size_t n = lo.size();
  bool near = lo_.size() == n;
  for (size_t i = 0; near && i < n; i++)
    near = ((lo[i] - lo_[i]).abs() <= 0.5 * kGrow).all() && ((hi[i] - hi_[i]).abs() <= 0.5 * kGrow).all();
  if (!near) {
    // non-finite bounds fail the test above every call: they are swept every call, as before
    lo_.resize(n);
    hi_.resize(n);
    for (size_t i = 0; i < n; i++) {
      lo_[i] = lo[i] - kGrow;
      hi_[i] = hi[i] + kGrow;
    }
    candidates_.clear();
    overlappingBoxPairs(lo_, hi_, pairOf, candidates_, order);
    sweeps_++;
    lo_ = lo;
    hi_ = hi;
  }
  for (const int k : candidates_) {
    const auto [i, j] = pairBones[k];
    if (boxesOverlap(lo[i], hi[i], lo[j], hi[j])) pairs.push_back(k);
  }
}

std::vector<std::pair<int, int>> interCharacterPairs(const std::vector<Bone>& bones,
                                                     const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [i, j] : pairs)
    if (bones[i].character != bones[j].character) out.emplace_back(i, j);
  return out;
}

const std::vector<int>& CapsulePairBoxes::overlapping(const std::vector<Bone>& bones, const double* frame,
                                                      const std::vector<double>& radius) {
  capsuleBoxes(bones, frame, radius, lo_, hi_);
  hits_.clear();
  for (size_t k = 0; k < pairs_.size(); k++) {
    const auto [i, j] = pairs_[k];
    if (boxesOverlap(lo_[i], hi_[i], lo_[j], hi_[j])) hits_.push_back(int(k));
  }
  return hits_;
}

}  // namespace duet
