#include "kinema/rigging/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace kinema {
namespace {

constexpr int kLeafTriangles = 8;

// Slab test of the segment a + t·d, t in [0, 1], against a box.
bool segment_meets_box(const Eigen::Vector3d& a, const Eigen::Vector3d& inverse_d, const Eigen::Vector3d& lower,
                       const Eigen::Vector3d& upper) {
  double near = 0.0, far = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    double t0 = (lower[axis] - a[axis]) * inverse_d[axis];
    double t1 = (upper[axis] - a[axis]) * inverse_d[axis];
    if (t0 > t1) std::swap(t0, t1);
    // NaN (0 · ∞: the segment lies in a slab's plane) keeps the bounds as they are.
    if (t0 > near) near = t0;
    if (t1 < far) far = t1;
    if (near > far) return false;
  }
  return true;
}

}  // namespace

TriangleBvh::TriangleBvh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) : V_(V), F_(F) {
  const int faces = static_cast<int>(F.rows());
  order_.resize(faces);
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<Eigen::Vector3d> centroids(faces);
  for (int f = 0; f < faces; ++f)
    centroids[f] = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))).transpose() / 3.0;
  nodes_.reserve(2 * (faces / kLeafTriangles + 1));
  if (faces > 0) build(0, faces, centroids);
}

int TriangleBvh::build(int first, int count, const std::vector<Eigen::Vector3d>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(INFINITY), upper = -lower;
  Eigen::Vector3d centre_lower = lower, centre_upper = upper;
  for (int k = first; k < first + count; ++k) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p = V_.row(F_(order_[k], c)).transpose();
      lower = lower.cwiseMin(p);
      upper = upper.cwiseMax(p);
    }
    centre_lower = centre_lower.cwiseMin(centroids[order_[k]]);
    centre_upper = centre_upper.cwiseMax(centroids[order_[k]]);
  }
  nodes_[index].lower = lower;
  nodes_[index].upper = upper;
  int axis = 0;
  (centre_upper - centre_lower).maxCoeff(&axis);
  if (count <= kLeafTriangles || centre_upper[axis] == centre_lower[axis]) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int x, int y) { return centroids[x][axis] < centroids[y][axis]; });
  build(first, half, centroids);
  const int right = build(first + half, count - half, centroids);
  nodes_[index].right = right;
  return index;
}

bool line_meets_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& p0,
                         const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, double& t, double& u, double& v) {
  const Eigen::Vector3d e1 = p1 - p0, e2 = p2 - p0;
  const Eigen::Vector3d p = d.cross(e2);
  const double determinant = e1.dot(p);
  if (!(std::abs(determinant) > 1e-12 * e1.cross(e2).norm() * d.norm())) return false;
  const double inverse = 1.0 / determinant;
  const Eigen::Vector3d s = a - p0;
  u = s.dot(p) * inverse;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = s.cross(e1);
  v = d.dot(q) * inverse;
  if (v < 0.0 || u + v > 1.0) return false;
  t = e2.dot(q) * inverse;
  return true;
}

// The open segment a + t·d, t in (0, 1).
bool TriangleBvh::triangle_crosses(int face, const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                                   int from_vertex) const {
  const int i0 = F_(face, 0), i1 = F_(face, 1), i2 = F_(face, 2);
  if (i0 == from_vertex || i1 == from_vertex || i2 == from_vertex) return false;
  double t, u, v;
  return line_meets_triangle(a, d, V_.row(i0).transpose(), V_.row(i1).transpose(), V_.row(i2).transpose(), t, u, v) &&
         t > 1e-9 && t < 1.0 - 1e-9;
}

bool TriangleBvh::segment_crosses(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int from_vertex) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d d = b - a;
  const Eigen::Vector3d inverse_d = d.cwiseInverse();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!segment_meets_box(a, inverse_d, node.lower, node.upper)) continue;
    if (node.right < 0) {
      for (int k = node.first; k < node.first + node.count; ++k)
        if (triangle_crosses(order_[k], a, d, from_vertex)) return true;
      continue;
    }
    const int left = static_cast<int>(&node - nodes_.data()) + 1;
    stack[top++] = node.right;
    stack[top++] = left;
  }
  return false;
}

}  // namespace kinema
