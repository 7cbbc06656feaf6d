#pragma once
// A synthetic course rig with weights as solvers leave them: a tube along +x
// around a chain of 18 unit bones, each vertex weighted on up to 18 bones by
// an exponential falloff along the chain (so every weight moves the vertex by
// far more than 1e-7 of the size), two small negative weights per vertex
// (-1e-8 down to -7.5e-5, as bounded biharmonic weights leave them), rows
// summing to 1. The first ring has only four non-zero weights. One clip bends
// and twists a few bones; the IK effector is the last bone.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace kinema_test {

struct DenseRig {
  static constexpr int kBones = 18, kRings = 37, kAround = 8;
  Eigen::MatrixXd V, W;  // #V×3 rest positions, #V×18 weights (the file's, as written)
  Eigen::MatrixXi F;

  DenseRig() {
    V.resize(kRings * kAround, 3);
    W.resize(kRings * kAround, kBones);
    for (int r = 0; r < kRings; ++r)
      for (int a = 0; a < kAround; ++a) {
        const int j = r * kAround + a;
        const double angle = 2.0 * 3.14159265358979323846 * a / kAround, x = 0.5 * r;
        V.row(j) << x, 0.3 * std::cos(angle), 0.3 * std::sin(angle);
        for (int i = 0; i < kBones; ++i) W(j, i) = (r > 0 || i < 4) ? std::exp(-std::abs(x - (i + 0.5)) / 1.5) : 0.0;
        W.row(j) /= W.row(j).sum();
        // Two negatives per vertex on bones that differ from vertex to vertex;
        // the heaviest weight takes up the difference, so the row sums to 1.
        const int n1 = (4 + 7 * j) % kBones, n2 = (9 + 11 * j) % kBones;  // never equal
        if (r > 0) {
          Eigen::Index heaviest;
          W.row(j).maxCoeff(&heaviest);
          if (n1 != heaviest && n2 != heaviest) {
            const double before = W(j, n1) + W(j, n2);
            W(j, n1) = -1e-8 * std::pow(7500.0, (j % 13) / 12.0);  // -1e-8 .. -7.5e-5
            W(j, n2) = -3e-7;
            W(j, heaviest) += before - W(j, n1) - W(j, n2);
          }
        }
      }
    F.resize((kRings - 1) * kAround * 2, 3);
    int f = 0;
    for (int r = 0; r + 1 < kRings; ++r)
      for (int a = 0; a < kAround; ++a) {
        const int i = r * kAround + a, j = r * kAround + (a + 1) % kAround;
        F.row(f++) << i, j, j + kAround;
        F.row(f++) << i, j + kAround, i + kAround;
      }
  }

  double size() const { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }

  // Writes dense.json, dense.ply and dense.dmat into dir; returns the .json's path.
  std::string write(const std::string& dir) const {
    char number[40];
    auto put = [&](double value) {
      std::snprintf(number, sizeof number, "%.17g", value);
      return std::string(number);
    };
    std::ofstream ply(dir + "/dense.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex " << V.rows()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << F.rows()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (Eigen::Index j = 0; j < V.rows(); ++j) ply << put(V(j, 0)) << " " << put(V(j, 1)) << " " << put(V(j, 2)) << "\n";
    for (Eigen::Index f = 0; f < F.rows(); ++f) ply << "3 " << F(f, 0) << " " << F(f, 1) << " " << F(f, 2) << "\n";
    std::ofstream dmat(dir + "/dense.dmat");
    dmat << W.cols() << " " << W.rows() << "\n";
    for (Eigen::Index c = 0; c < W.cols(); ++c)
      for (Eigen::Index r = 0; r < W.rows(); ++r) dmat << put(W(r, c)) << "\n";
    std::ofstream json(dir + "/dense.json");
    json << "{\"model\":{\"file\":\"dense.ply\"},\"weights\":{\"file\":\"dense.dmat\"},\"ik_constraints\":17,"
         << "\"fk_animation\":[{\"bone_id\":3,\"keys\":[{\"t\":0,\"xzx\":[0,0,0]},{\"t\":1,\"xzx\":[20,50,0]}]},"
         << "{\"bone_id\":9,\"keys\":[{\"t\":0,\"xzx\":[0,0,0]},{\"t\":1,\"xzx\":[0,-70,40]}]}],\"bones\":[";
    for (int i = 0; i < kBones; ++i)
      json << (i ? "," : "") << "{\"parent_id\":" << i - 1 << ",\"weight_id\":" << i << ",\"length\":1,\"rest_T\":[[1,0,0,"
           << i << "],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}";
    json << "]}\n";
    return dir + "/dense.json";
  }
};

}  // namespace kinema_test
