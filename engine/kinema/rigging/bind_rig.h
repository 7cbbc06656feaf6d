#pragma once
// A rig from a mesh and a skeleton: the skeleton's bones, clips and IK
// effectors, the mesh's surface and appearance, and weights by bone heat
// (bone_heat_job.h). What `kinema bind` writes.
//
// Inputs:
//   mesh            a loaded model whose rest mesh (V, F, UV, materials,
//                   textures) is bound; its own skeleton and skin, if any, are
//                   replaced
//   skeleton        a loaded model whose skeleton, clips and IK effectors and
//                   targets are kept (in the same space as the mesh)
//   max_influences  1..kMaxInfluences weights per vertex
// Outputs:
//   returns  the rig: W dense (#V×#columns; each bone a column, its
//            weight_index, when the skeleton named none), the compact skin
//            from it, N recomputed
//   notes    what the binding fell back on (BoneHeatJob::notes) and what of
//            the mesh's file the rig does not carry (morph targets), one line each
#include <string>
#include <vector>

#include "kinema/runtime/model.h"

namespace kinema {

Model bind_rig(const Model& mesh, const Model& skeleton, int max_influences, std::vector<std::string>& notes);

}  // namespace kinema
