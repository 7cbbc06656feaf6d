#pragma once
// Automatic skin weights by bone heat (Baran and Popović, "Automatic Rigging
// and Animation of 3D Characters", SIGGRAPH 2007), the method of Blender's
// "With Automatic Weights".
//
// Each bone is a heat source along its segment, from its joint rest_T·0 to its
// tip rest_T·(length, 0, 0). For every bone i the weights w_i solve, on the
// surface,
//   (−Δ + H) w_i = H p_i
// with Δ the cotangent Laplacian. A vertex j gets heat from the bones nearest
// to it (within 1e-4 of the nearest distance d_j) that it sees, k_j of them:
// those whose closest point the straight segment from the vertex reaches
// without crossing the mesh (triangle_bvh.h). Then H_jj = k_j / d_j² and
// p_i(j) = 1/k_j for each of them; a vertex that sees none of its nearest
// bones gets no heat (H_jj = 0) and takes its weights from its neighbours.
// These are the rules of Blender's bone heat, including its distance, which
// is d / (0.5·(cos + 1.001)) with cos the cosine between the vertex normal and
// the direction away from the bone, so that a bone behind the surface is
// nearer than one in front of it. On the course robot arm they put the worst
// vertex 9.4 % of the size from where the course's own weights put it, where
// Baran's nearest *visible* bone put it 13.1 % away (docs/rigging.md). Ties have one
// more rule: a vertex behind a bone's joint (its projection falls before the
// joint) is left to the other bones at that distance, the bone ending or
// sitting at that joint, when there are any.
//
// With Blender's scaling of the Laplacian, the mass of a vertex is the area
// of its triangles, M, and with the cotangent stiffness K = −MΔ the system is
// symmetric, (K + M H) w_i = M H p_i, so that one sparse Cholesky
// factorisation serves every bone. Since constants lie in K's kernel, each
// vertex's weights sum to 1.
//
// Then each vertex's weights are clamped to [0, 1], those below kMinBoneHeat
// are dropped, the largest max_influences are kept, and the row renormalised.
//
// Vertices at the same position (glTF and OBJ split them at UV seams and
// normal creases) are welded for the solve, so that heat crosses seams, and
// get the same weights. Stated fallbacks, each reported in `notes`:
//   - a degenerate triangle (zero area, or two corners at one position) is
//     left out of the Laplacian;
//   - a connected part that no bone sees, a part whose every triangle is
//     degenerate, and a vertex in no triangle follow, with weight 1, the bone
//     nearest to them;
//   - a bone that ends up with no weight on any vertex is named, with why: no
//     vertex sees it first, or it is never among a vertex's largest weights.
//
// Inputs:
//   V               #V×3 rest positions, finite
//   F               #F×3 triangles, 0-based
//   skeleton        the rest skeleton; the heat sources are the bones with a
//                   weight column (weight_index ≥ 0), or every bone (column =
//                   its index) when none has one
//   max_influences  1..kMaxInfluences weights kept per vertex
// Outputs:
//   W      #V×#columns weights: every row in [0, 1] and summing to 1
//   notes  the fallbacks taken, one line each
//
// Validate() rejects, with a kinema::Error naming the rule: no vertices or no
// triangles, a non-finite vertex, a triangle index outside [0, #V), an empty
// skeleton, a bone whose segment is not finite, two bones sharing a weight
// column, max_influences outside [1, kMaxInfluences], and a skeleton that is
// nowhere near the mesh (every bone farther than the mesh's size, its
// bounding-box diagonal, from every vertex: different units or placement).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "kinema/runtime/bone.h"

namespace kinema {

constexpr double kMinBoneHeat = 1e-3;

struct BoneHeatJob {
  // Inputs
  const Eigen::MatrixXd* V = nullptr;
  const Eigen::MatrixXi* F = nullptr;
  const Skeleton* skeleton = nullptr;
  int max_influences = 4;

  // Outputs
  Eigen::MatrixXd W;
  std::vector<std::string> notes;

  void Validate() const;
  void Run();
};

}  // namespace kinema
