#include "kinema/document/opened_file.h"

#include "kinema/document/document_file.h"
#include "kinema/document/document_model.h"
#include "kinema/offline/load_model.h"
#include "kinema/runtime/forward_kinematics.h"
#include "kinema/runtime/linear_blend_skinning.h"
#include "kinema/runtime/per_vertex_normals.h"
#include "kinema/runtime/pose_at.h"

namespace kinema {

OpenedFile open_rig_or_document(const std::string& path) {
  OpenedFile opened;
  if (!is_document_path(path)) {
    opened.model = load_model(path);
    return opened;
  }
  return opened_document(open_document(path));
}

OpenedFile opened_document(const Document& doc) {
  OpenedFile opened;
  opened.model = document_model(doc);
  opened.rig = doc.rig->path;
  opened.current_clip = doc.state.current;
  ModelPose saved;
  shown_pose(doc, saved.skeleton, saved.T);
  saved.clip = doc.state.current;
  saved.time = doc.time;
  saved.morphs = shown_morph_weights(doc);
  opened.saved = std::move(saved);
  return opened;
}

ModelPose model_pose_at(const Model& model, int clip, double t) {
  ModelPose pose;
  pose.clip = clip;
  pose.time = t;
  pose_at(model, clip, t, pose.skeleton, pose.T);
  pose.morphs = morph_weights_at(model, clip, t);
  return pose;
}

ModelPose model_pose_of(const Model& model, const Skeleton& posed) {
  ModelPose pose;
  pose.skeleton = posed;
  forward_kinematics(pose.skeleton, pose.T);
  pose.morphs = default_morph_weights(model.morphs);
  return pose;
}

void posed_mesh(const Model& model, const ModelPose& pose, SkinningMethod method, Eigen::MatrixXd& U,
                Eigen::MatrixXd* NU) {
  if (method == SkinningMethod::Lbs && model.W.size() > 0) {
    linear_blend_skinning(model.V, pose.skeleton, pose.T, model.W, U);
    if (NU) per_vertex_normals(U, model.F, *NU);
    return;
  }
  // The rest mesh is skinned in place unless morph targets move it first.
  const Eigen::MatrixXd no_normals(0, 3);
  Eigen::MatrixXd morphed, morphed_normals, unused;
  const Eigen::MatrixXd* V = &model.V;
  const Eigen::MatrixXd* N = &model.N;
  if (!model.morphs.empty()) {
    morph_mesh(model.morphs, pose.morphs, model.V, model.N, morphed, morphed_normals);
    V = &morphed, N = &morphed_normals;
  }
  skin_reference(method, model.skin, *V, NU ? *N : no_normals, pose.T, U, NU ? *NU : unused);
}

}  // namespace kinema
