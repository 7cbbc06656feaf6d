// kinema bind's bone heat on any mesh a PLY file can hold: the input is a
// whole .ply file; a mesh that reads is bound to a chain of three bones down
// its bounding box's diagonal. Whatever the mesh (degenerate, non-manifold,
// in pieces, huge or tiny coordinates), bind either refuses it with an Error
// or gives every vertex finite weights in [0, 1] summing to 1.
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "kinema/offline/read_ply.h"
#include "kinema/rigging/bone_heat_job.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  try {
    kinema::parse_ply("fuzz.ply", std::string(reinterpret_cast<const char*>(data), size), V, F);
  } catch (const kinema::Error&) {
    return 0;
  }
  // Large meshes take seconds under the sanitizers; the benchmarks and tests cover them.
  if (V.rows() == 0 || V.rows() > 2000 || F.rows() > 4000) return 0;
  const Eigen::Vector3d lower = V.colwise().minCoeff().transpose(), upper = V.colwise().maxCoeff().transpose();
  const Eigen::Vector3d diagonal = upper - lower;
  kinema::Skeleton skeleton(3);
  for (int i = 0; i < 3; ++i) {
    skeleton[i].name = "bone" + std::to_string(i);
    skeleton[i].parent = i - 1;
    skeleton[i].length = diagonal.norm() / 3.0;
    const Eigen::Vector3d direction = diagonal.norm() > 0 ? Eigen::Vector3d(diagonal.normalized()) : Eigen::Vector3d::UnitX();
    skeleton[i].rest_T = Eigen::Translation3d(lower + diagonal * (i / 3.0)) *
                         Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), direction);
  }
  kinema::BoneHeatJob job;
  job.V = &V;
  job.F = &F;
  job.skeleton = &skeleton;
  try {
    job.Run();
  } catch (const kinema::Error&) {
    return 0;
  }
  if (job.W.rows() != V.rows() || !job.W.allFinite()) std::abort();
  for (Eigen::Index j = 0; j < job.W.rows(); ++j)
    if (job.W.row(j).minCoeff() < 0 || job.W.row(j).maxCoeff() > 1 || std::abs(job.W.row(j).sum() - 1) > 1e-9) std::abort();
  return 0;
}
