// Area-weighted vertex normals on triangles placed by hand.
#include "kinema/runtime/per_vertex_normals.h"

#include <gtest/gtest.h>

#include <cmath>

using kinema::per_vertex_normals;

TEST(PerVertexNormals, CounterClockwiseTriangleFacesTheViewer) {
  // In the xz plane, counter-clockwise seen from +y: (0,0,1) × (1,0,0) = +y.
  Eigen::MatrixXd V(3, 3), N;
  V << 0, 0, 0, 0, 0, 1, 1, 0, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  per_vertex_normals(V, F, N);
  for (int v = 0; v < 3; ++v) EXPECT_LT((N.row(v) - Eigen::RowVector3d(0, 1, 0)).norm(), 1e-15);
}

TEST(PerVertexNormals, WeightsAdjacentFacesByArea) {
  // Vertex 0 is on a face of area 2 facing +z and a face of area 1/2 facing +y:
  // the sum of twice-area normals is (0, 1, 4), normalised by √17.
  Eigen::MatrixXd V(5, 3), N;
  V << 0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 1, 1, 0, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 3, 4;
  per_vertex_normals(V, F, N);
  EXPECT_LT((N.row(0) - Eigen::RowVector3d(0, 1, 4) / std::sqrt(17.0)).norm(), 1e-15);
  EXPECT_LT((N.row(1) - Eigen::RowVector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((N.row(3) - Eigen::RowVector3d(0, 1, 0)).norm(), 1e-15);
}

TEST(PerVertexNormals, IsolatedAndDegenerateVerticesGetPlusZ) {
  // Vertices 0..2 form a zero-area triangle (collinear); vertex 3 is on no face.
  Eigen::MatrixXd V(4, 3), N;
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 5, 5, 5;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  per_vertex_normals(V, F, N);
  ASSERT_EQ(N.rows(), 4);
  for (int v = 0; v < 4; ++v) EXPECT_EQ(N.row(v), Eigen::RowVector3d(0, 0, 1)) << "vertex " << v;
}

TEST(PerVertexNormals, NormalsAreUnitLength) {
  // A tetrahedron: every vertex gets a unit normal pointing away from the centre.
  Eigen::MatrixXd V(4, 3), N;
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::MatrixXi F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  per_vertex_normals(V, F, N);
  const Eigen::RowVector3d centre(0.25, 0.25, 0.25);
  for (int v = 0; v < 4; ++v) {
    EXPECT_NEAR(N.row(v).norm(), 1.0, 1e-12);
    EXPECT_GT(N.row(v).dot(V.row(v) - centre), 0.0) << "vertex " << v;
  }
}
