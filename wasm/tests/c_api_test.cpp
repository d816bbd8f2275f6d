// Tests of the C API (wasm/src/api/duet_c_api.h), natively.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "api/duet_c_api.h"
#include "mesh/interaction_mesh.h"

TEST(CApi, MeshEdgesBufferProtocol) {
  double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  std::vector<int> out(64, -7);
  int e = duet_interaction_mesh_edges(tet, 5, out.data(), 32);
  ASSERT_GT(e, 0);
  auto ref = duet::interactionMeshEdges(tet, 5);
  ASSERT_EQ(e, int(ref.size()));
  for (int k = 0; k < e; ++k) {
    EXPECT_EQ(out[2 * k], ref[k].first);
    EXPECT_EQ(out[2 * k + 1], ref[k].second);
  }
  EXPECT_EQ(duet_interaction_mesh_edges(tet, 5, out.data(), 2), -e);  // too small: -(needed)
  EXPECT_EQ(duet_interaction_mesh_edges(tet, 5, nullptr, 0), -e);
  EXPECT_EQ(duet_interaction_mesh_edges(tet, 0, out.data(), 4), 0);
  EXPECT_EQ(duet_interaction_mesh_edges(nullptr, 3, out.data(), 4), -1);
  EXPECT_EQ(duet_interaction_mesh_edges(tet, -1, out.data(), 4), -1);
  tet[4] = NAN;
  EXPECT_EQ(duet_interaction_mesh_edges(tet, 5, out.data(), 32), -1);
}

TEST(CApi, SupportPolygon) {
  double xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0, 0.5, 0.5};
  double out[12];
  ASSERT_EQ(duet_support_polygon(xy, 6, out, 6), 4);
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 0);
  EXPECT_EQ(out[2], 1);
  EXPECT_EQ(out[3], 0);
  EXPECT_EQ(duet_support_polygon(xy, 6, out, 2), 4);  // h even if the buffer is short
  EXPECT_EQ(duet_support_polygon(nullptr, 2, out, 2), -1);
}

TEST(CApi, ThreadsAndVersion) {
  EXPECT_GE(duet_threads(), 1);
  std::string v = duet_version();
  EXPECT_EQ(v.rfind("duet-engine ", 0), 0u) << v;
  EXPECT_NE(v.find("native"), std::string::npos) << v;
  EXPECT_NE(v.find("CGAL"), std::string::npos) << v;
  EXPECT_NE(v.find("spade"), std::string::npos) << v;
  EXPECT_EQ(duet_version(), duet_version());  // static storage
}
