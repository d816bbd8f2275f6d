// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/prop_support.h"

#include <array>

#include "geometry/prop_box.h"

namespace duet {

std::vector<int> restingVertices(const SceneInput& s, int character, int f) {
  std::vector<int> out;
  auto ref = [&](int v) {
    const double* p = &s.positions[(size_t(f) * s.vertices + v) * 3];
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  for (const Prop& prop : s.props) {
    if (!prop.fixed) continue;
    std::array<Eigen::Vector3d, 8> c;
    for (int k = 0; k < 8; k++) c[k] = ref(prop.points[k]);
    const PropBox box = boxFromCorners(c);
    int top = 0;
    for (int face = 1; face < 6; face++)
      if (outwardNormal(box, face).y() > outwardNormal(box, top).y()) top = face;
    const Eigen::Vector3d up = outwardNormal(box, top);
    if (up.y() < 0.7) continue;  // no face to sit on (a wall)
    const int axis = top / 2;
    for (int v = 0; v < s.vertices; v++) {
      if (s.vertexCharacter[v] != character) continue;
      const Eigen::Vector3d q = ref(v) - box.origin;
      const double height = q.dot(box.axis[axis]) - (top % 2 ? box.length[axis] : 0.0);
      bool over = (top % 2 ? height : -height) >= 0 && std::abs(height) <= kRestHeight;
      for (int k = 0; k < 3 && over; k++)
        if (k != axis) over = q.dot(box.axis[k]) >= 0 && q.dot(box.axis[k]) <= box.length[k];
      if (over) out.push_back(v);
    }
  }
  return out;
}

}  // namespace duet
