#include "kinema/rigging/bind_rig.h"

#include <algorithm>

#include "kinema/rigging/bone_heat_job.h"
#include "kinema/runtime/per_vertex_normals.h"

namespace kinema {

Model bind_rig(const Model& mesh, const Model& skeleton, int max_influences, std::vector<std::string>& notes) {
  Model rig;
  rig.path = mesh.path;
  rig.format = "course";
  rig.skeleton = skeleton.skeleton;
  if (std::none_of(rig.skeleton.begin(), rig.skeleton.end(), [](const Bone& b) { return b.weight_index >= 0; }))
    for (size_t i = 0; i < rig.skeleton.size(); ++i) rig.skeleton[i].weight_index = static_cast<int>(i);
  for (Bone& bone : rig.skeleton) bone.motion = Eigen::Affine3d::Identity();
  rig.clips = skeleton.clips;
  rig.ik_effectors = skeleton.ik_effectors;
  rig.ik_targets = skeleton.ik_targets;
  rig.V = mesh.V;
  rig.F = mesh.F;
  rig.UV = mesh.UV;
  rig.face_material = mesh.face_material;
  rig.materials = mesh.materials;
  rig.textures = mesh.textures;

  BoneHeatJob job;
  job.V = &rig.V;
  job.F = &rig.F;
  job.skeleton = &rig.skeleton;
  job.max_influences = max_influences;
  job.Run();
  rig.W = std::move(job.W);
  notes = std::move(job.notes);
  if (!mesh.morphs.empty())
    notes.push_back("the mesh's morph targets are not carried into the bound rig (" + std::to_string(mesh.morphs.size()) +
                    " set" + (mesh.morphs.size() == 1 ? "" : "s") + ")");
  per_vertex_normals(rig.V, rig.F, rig.N);
  rig.renormalised_vertices = build_compact_skin(rig.skeleton, rig.V, rig.W, max_influences, rig.skin);
  return rig;
}

}  // namespace kinema
