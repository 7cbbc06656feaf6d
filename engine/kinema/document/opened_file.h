#pragma once
// What every command and the Python module work on: a rig file (course .json,
// .gltf, .glb) as loaded, or a Kinema document (.kinema) seen as a model
// (document_model: the rig with the document's bones, clips and IK targets)
// with the pose its editor showed when it was saved; and the posed mesh of it.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "kinema/document/document.h"
#include "kinema/runtime/model.h"
#include "kinema/runtime/skin_job.h"

namespace kinema {

// A pose of a model: everything skinning needs.
struct ModelPose {
  Skeleton skeleton;    // with the pose's angles (and a glTF clip's motion)
  Transforms T;         // rest -> pose space per bone
  MorphWeights morphs;  // per morph set, per target
  int clip = -1;        // the clip it was taken from, -1 for none
  double time = 0.0;
};

struct OpenedFile {
  Model model;
  std::string rig;                // a document's rig file; empty for a rig
  int current_clip = -1;          // a document's clip being edited; -1 for a rig
  std::optional<ModelPose> saved;  // a document's shown pose
};

// Loads a rig (load_model) or opens a document (open_document); throws
// kinema::Error naming the file.
OpenedFile open_rig_or_document(const std::string& path);

// A document as it is now, seen as a model with its shown pose.
OpenedFile opened_document(const Document& doc);

// The pose of clip (-1: none, the skeleton's own angles) at t seconds, with
// the clip's morph weights (pose_at, morph_weights_at).
ModelPose model_pose_at(const Model& model, int clip, double t);

// The pose given by per-bone angles (posed: model.skeleton with other xzx),
// with the default morph weights.
ModelPose model_pose_of(const Model& model, const Skeleton& posed);

// The double-precision skinned mesh of a pose: LBS of a course rig's dense
// weights exactly as SPEC §1 writes it (its normals: per_vertex_normals of the
// posed mesh, as the rest normals are of the rest mesh), else morph targets
// first and then the skin (glTF 2.0 §3.7.2.2) by skin_reference.
//
// Outputs:
//   U   #V×3 pose-space positions
//   NU  #V×3 pose-space unit normals; not computed when null
void posed_mesh(const Model& model, const ModelPose& pose, SkinningMethod method, Eigen::MatrixXd& U,
                Eigen::MatrixXd* NU = nullptr);

}  // namespace kinema
