#pragma once
// The synthetic rig of the CPU skinning benchmarks (skinning_bench.cpp,
// ozz_skinning_bench.cpp), fixed seed: kVertices vertices, kBones bones with
// random rigid transforms, distinct random bones per vertex with random
// positive weights summing to 1, random positions in [-1, 1]³ and random unit
// normals, with room for the outputs.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "kinema/runtime/bone_palette.h"
#include "kinema/runtime/compact_skin.h"

namespace kinema::bench {

constexpr std::size_t kVertices = 1000000;
constexpr int kBones = 64;

struct SyntheticRig {
  Transforms T;
  CompactSkin skin;
  std::vector<float> rest, rest_normals, palette, positions, normals;

  // `influences` non-zero weights per vertex in `slots` slots; with more than
  // four, every fifth weight is a small negative (rows still sum to 1).
  SyntheticRig(int influences, int slots, std::size_t vertices = kVertices) {
    std::mt19937 random(20080101u);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    for (int i = 0; i < kBones; ++i) {
      Eigen::Affine3d M(Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random)).normalized());
      M.translation() = Eigen::Vector3d(unit(random), unit(random), unit(random));
      T.push_back(M);
    }
    bone_palette(T, palette);
    skin.influences = slots;
    std::vector<std::uint16_t> order(kBones);
    std::iota(order.begin(), order.end(), 0);
    std::vector<float> w(influences);
    std::vector<std::uint16_t> indices;
    for (std::size_t j = 0; j < vertices; ++j) {
      std::shuffle(order.begin(), order.end(), random);  // distinct bones per vertex
      float sum = 0.0f;
      for (int k = 0; k < influences; ++k)
        sum += (w[k] = influences > 4 && k % 5 == 4 ? -1e-5f : 0.01f + std::abs(unit(random)));
      for (int k = 0; k < slots; ++k) {
        indices.push_back(k < influences ? order[k] : 0);
        skin.weights.push_back(k < influences ? w[k] / sum : 0.0f);
      }
      const Eigen::Vector3f n = Eigen::Vector3f(unit(random), unit(random), unit(random)).normalized();
      for (int c = 0; c < 3; ++c) {
        rest.push_back(unit(random));
        rest_normals.push_back(n[c]);
      }
    }
    skin.set_bones(std::move(indices));
    positions.resize(rest.size());
    normals.resize(rest.size());
  }
};

}  // namespace kinema::bench
