#pragma once
// A bounding volume hierarchy over a triangle mesh, for the one question bone
// heat asks of it (bone_heat_job.h): does the segment from a surface vertex to
// a bone leave the mesh, that is, cross one of its triangles?
//
// Inputs (constructor):
//   V  #V×3 positions
//   F  #F×3 triangles, indices in [0, #V) (the caller validates them)
// Query:
//   segment_crosses(a, b, from_vertex)  true when the open segment (a, b)
//     meets a triangle that does not have from_vertex as a corner (the
//     triangles around the vertex the segment starts at always touch it);
//     pass -1 to test every triangle. Degenerate triangles never count.
// Nodes split at the median of their longest axis, eight triangles a leaf;
// the tree holds its boxes and leaves in flat arrays.
#include <Eigen/Geometry>
#include <vector>

namespace kinema {

// Where the line a + t·d meets the triangle (p0, p1, p2), by Möller–Trumbore:
// false when it misses or runs parallel to it (or the triangle is degenerate);
// else t and the barycentric u, v of the hit (p0 + u·(p1 − p0) + v·(p2 − p0)),
// for t of either sign.
bool line_meets_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& p0,
                         const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, double& t, double& u, double& v);

class TriangleBvh {
 public:
  TriangleBvh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

  bool segment_crosses(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int from_vertex) const;

 private:
  struct Node {
    Eigen::Vector3d lower, upper;
    int first = 0, count = 0;  // leaf: triangles order_[first, first + count)
    int right = -1;            // inner node: the left child follows it; -1 for a leaf
  };
  int build(int first, int count, const std::vector<Eigen::Vector3d>& centroids);
  bool triangle_crosses(int face, const Eigen::Vector3d& a, const Eigen::Vector3d& d, int from_vertex) const;

  const Eigen::MatrixXd& V_;
  const Eigen::MatrixXi& F_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace kinema
