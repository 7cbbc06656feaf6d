#pragma once
// Writes a model as glTF 2.0 for other tools, in a .gltf with its buffer
// embedded (base64) or a .glb, in one of two ways.
//
// From the source (`source` set: the glTF file the model was loaded from, a
// document's rig). The file comes back as it came, with only what Kinema
// owns replaced (SPEC §4: a round trip keeps the file), so every part Kinema
// does not edit is kept: vertex attributes, morph targets, materials,
// textures, cameras, lights, nodes and their names, scenes, extensions and
// extras, all as the source's JSON holds them.
//   - animations: the chosen clips, in order. A clip that is a source
//     animation not edited in Kinema (no keys, no morph keys) is that
//     animation, copied as it came. An edited one keeps every channel of the
//     source animation but those of the nodes whose bones it keys, which are
//     sampled (below) from the pose Kinema plays, G(node) = T_bone · bind; a
//     clip authored in Kinema samples every bone's node. A node stored as a
//     matrix becomes the TRS it equals when it gets channels. The weights of
//     each morph set the clip keys are sampled too; its other weights
//     channels are kept. Source animations not chosen are left out.
//   - node.weights: a morph set's default weights, where the user changed them.
//   - extras.kinema: joint limits on the bones' nodes, IK targets on the
//     default scene, a clip's length on its animation where the animation's
//     own span [0, end] does not say it; other extras are kept.
//   - buffers: one, the file's own (the BIN chunk of a .glb). Images kept as
//     files or data URIs are moved into it as the bytes they came as. Buffer
//     views and accessors nothing uses any more (a replaced animation's) are
//     dropped and the rest packed once each, so shared data stays shared;
//     when the file uses an extension Kinema does not know, which may
//     reference data by its own means, every byte stays instead. Draco and
//     meshopt compression are not kept: the meshes are written decoded
//     (gltf_decompress.h), as plain glTF, and left_out says so.
// Run() throws when the file changed since the model was loaded from it
// (another bone list or morph target count, a clip's animation missing) and
// when a node to animate has a sheared matrix.
//
// Rebuilt from the model (no source: a course rig, a PLY; what the rest of
// this comment describes): the rest mesh (positions, normals, triangles), a
// skin with one joint node per bone, and the chosen clips as animations;
// left_out is then what the model read past (Model::unkept).
//
// Joints. For bone i, the joint's global transform is G_i(t) = T_i(t) · rest_T_i
// and its inverse bind matrix is IBM_i = rest_T_i⁻¹, so G_i · IBM_i = T_i and
// glTF's skinning Σ w·G·IBM·p is exactly SPEC §1's LBS. The joint node's local
// transform is L_i = G_parent⁻¹ · G_i; for a course rig that is
// rest_T_parent⁻¹ · rest_T_i · R(xzx_i(t)): a constant translation and a
// rotation, so a keyframed bone gets one rotation channel. A glTF-sourced clip
// (T from a transform animation) is written the same way, with translation and
// scale channels where they move. Node k = bone k; then one root node with the
// identity transform, parent of every root bone (the skin's skeleton); then
// the mesh node. Vertices with no weight at all (the compact skin's identity
// slot) are weighted to that root node, added as the last joint with the
// identity as its inverse bind matrix, so they stay at rest as in Kinema; the
// root is a joint only when some vertex needs it.
//
// Rigid parts (model.rigid_parts, a glTF mesh node without a skin) go back as
// they came: each is a mesh without a skin on its bone's joint node, its
// vertices in that node's space (rest_T_i⁻¹ · V), so a viewer moves it with the
// node and load_gltf gives it back to the same bone at the same rest positions.
// The mesh node holds only the other vertices, and is left out when there are
// none. On re-import the parts' vertices come first (in bone order), then the
// skinned ones.
//
// Materials go back as they came: base colour factor, metallic and
// roughness factors, and a base colour texture read through TEXCOORD_0 with
// its sampler's wrap and filter modes; each mesh has one primitive per
// material its triangles use. Textures are written as PNG (lossless, so the
// decoded pixels come back exactly; a JPEG source grows).
//
// Morph targets go back as targets of the mesh that holds their vertices
// (the skinned mesh, or a rigid part's mesh), dense, with mesh.weights the
// defaults and mesh.extras.targetNames the names; a skinned mesh of one set
// keeps the set's name. A clip's morph channels and morph keys (the editor's
// tracks) become one "weights" channel on that mesh's node: a channel exactly
// as it came when the mesh holds one set and no keys; otherwise sampled,
// LINEAR, at every key and bone sample time (every 1/fps s between
// Catmull-Rom keys, and just before each step key).
//
// Kinema's own data, which glTF cannot express, goes in extras under
// "kinema", where load_gltf reads it back: a joint's finite limits on its
// node ({"limits": [{"axis": 0..2, "min": degrees, "max": degrees}]}, a free
// side left out), the IK targets on the
// scene ({"ik_targets": [{"bone", "position", "pinned"}]}), and an authored
// clip's length on its animation ({"length": seconds}).
//
// Weights. glTF wants them ≥ 0, so negative ones (course rigs from weight
// solvers) are clamped to 0 and each vertex renormalised; the job measures
// how far that moves the mesh (WeightClamp). JOINTS_n/WEIGHTS_n sets: as many
// as the vertex with the most positive weights needs.
//
// Sampling. Viewers interpolate glTF rotations by slerp, not Catmull-Rom on
// Euler angles, so each clip is sampled at every key time and on a uniform
// grid of at least `fps` samples per second spanning the clip, and written as
// LINEAR channels of quaternions kept sign-continuous (each sample on the
// same side as the previous one, so slerp never takes the long way round).
// Each interval is then halved, up to 10 times, while playback at its midpoint
// strays from the true pose by more than 2e-5 of the model size (the bounding
// box diagonal of the rest mesh; a joint's stray bounds how far it moves any
// point within that distance). A step track (or a glTF STEP channel) also gets
// a sample just before each key (the previous float time), so its jumps stay
// jumps. Poses are exact at samples up to float storage (about 1e-7 of the
// model size). Measured on re-import with load_gltf at every key and at two
// times inside each 1/60 s interval (tests/engine/export_gltf_test.cpp), the largest vertex or
// tip deviation is 7e-6 of the model size on the course robot arm (a bone
// spinning a full turn), 3e-6 on the default figure, and 1e-7 on the Fox's
// glTF clips, which are LINEAR already.
//
// Validate() rejects, with a kinema::Error naming the model's file and the rule:
//   - a null model, no bones, or more than kMaxExportBones bones
//   - a parent out of range or a parent cycle
//   - no vertices, V not #V×3, or a position that is not finite
//   - F not #F×3, or an index outside [0, #V)
//   - N neither empty (computed from V, F) nor #V×3
//   - a skin without #V vertices, influences outside [1, kMaxInfluences], or a
//     bone index above #bones
//   - a rigid part on no bone or on a bone that has one already, with a vertex
//     or face range outside the mesh or overlapping another part's, or with
//     a vertex not weighted 1 to its bone; a triangle joining two parts (or a
//     part and the skinned mesh)
//   - UV neither empty nor #V×2 finite; face materials neither empty nor one
//     per triangle, or naming a material that does not exist; a material
//     factor outside [0, 1], a texture that does not exist, or a texture
//     without UV; a texture whose pixels do not match its size
//   - fps not finite or outside [1, 1000]
//   - an IK target on no bone of the model, or at a position not finite
//   - a clip index outside [0, #clips) or listed twice, or a length not finite or negative
//   - a track whose bone is outside [0, #bones), or a transform clip whose
//     animation drives another number of bones
//   - a clip needing more than kMaxExportSamples sample times (duration × fps)
//   - morph sets that validate_morphs rejects, or a set spanning a rigid part
//     and another part; a clip's morph channel on no set or of another target
//     count, or a morph track on a target the model does not have
// Run() validates first and leaves the outputs untouched when invalid; it
// also throws when a sampled pose is not finite (garbage keys, or a joint
// scaled to zero, under which its children's local transforms are undefined).
#include <cstddef>
#include <string>
#include <vector>

#include "kinema/runtime/model.h"

namespace kinema {

constexpr std::size_t kMaxExportBones = 65534;       // joints are unsigned shorts, plus the root
constexpr std::size_t kMaxExportSamples = 1000000;  // per clip

// What writing weights as glTF wants them (≥ 0) did to a rig with negatives.
struct WeightClamp {
  std::size_t clamped = 0;  // negative weights set to 0 (their vertices renormalised)
  double smallest = 0.0;    // the most negative of them
  double shift = 0.0;       // largest vertex displacement that causes, model units, by LBS
  int probe_poses = 0;      // over these poses: each bone bent 90° (θ2) alone
};

// How the buffer views are stored: as they are, or compressed with
// EXT_meshopt_compression (lossless: gltf_meshopt_encode.h).
enum class GltfCompression { None, Meshopt };

struct GltfExportJob {
  // Inputs
  const Model* model = nullptr;
  std::vector<int> clips;  // indices into model->clips, each written as one animation
  double fps = 60.0;       // samples per second between keys
  bool binary = false;     // .glb instead of .gltf
  std::string source;      // the glTF file the model was loaded from, or "" to rebuild the file
  GltfCompression compression = GltfCompression::None;

  // Outputs
  std::string bytes;     // the whole file
  std::size_t samples = 0;  // sample times written, over all animations
  WeightClamp clamp;        // the negative weights clamped on the way out (none from a source)
  std::vector<std::string> left_out;  // what the file held that the export does not, one line per kind

  void Validate() const;
  void Run();
};

// Runs the job (.glb when the path ends in .glb, any case, else .gltf) and
// writes the result with write_file_atomically; returns the job, its bytes
// cleared.
GltfExportJob export_gltf(const Model& model, const std::vector<int>& clips, double fps, const std::string& path,
                          const std::string& source, GltfCompression compression = GltfCompression::None);

// The glTF file to export a model from: its own file for a glTF model, else
// "" (rebuild it), and "" too when its skeleton was edited (Model::
// skeleton_edited). `rig` is a document's rig file, "" for a rig.
std::string gltf_export_source(const Model& model, const std::string& rig);

}  // namespace kinema
