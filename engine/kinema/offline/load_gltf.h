#pragma once
// Loads a glTF 2.0 file (.gltf with embedded or external buffers, or .glb):
// every skin's joints and every mesh node without a skin become bones (SPEC §4),
// the primitives' vertices become the mesh (by node index, then primitive, then vertex, unwelded),
// every animation becomes a clip played back exactly.
//
//   bones     one per (skin, joint), skin by skin in joint order: two skins
//             sharing a joint node get a bone each, since each has its own
//             inverse bind matrix. Name: the node's name, else "node<i>".
//             Parent: the bone of the nearest ancestor node that is a joint of
//             the same skin, else -1. weight_index -1 (influences are in skin).
//             Then one bone per rigid part (a mesh node without a skin that is
//             not a joint), in depth-first node order: parent the bone of the
//             nearest ancestor node that has one (a joint or a rigid part);
//             bind pose the node's rest transform relative to that ancestor
//             node, composed onto the ancestor bone's bind pose (the node's
//             global rest transform for a root). Its pose transform is
//             G(node, t) · bind⁻¹, as a joint's is G · IBM.
//   rest_T    the bind pose, made rigid: origin at the bone's bind position
//             (inverse(IBM)), +x towards the first child joint (node order)
//             that lies apart from it (a rigid part's, if it has none, towards
//             its first such child rigid part; a joint never points at a rigid
//             part, so a prop does not turn the hand holding it), the other
//             axes the bind orientation made orthonormal; length the distance
//             to that child. A rigid part here is a bone whose node carries a
//             mesh without a skin and that no skinned vertex weights. A leaf keeps its parent's direction and
//             length; a lone root takes its bind +x and a tenth of the mesh's
//             bounding-box diagonal. So zero angles pose the mesh exactly at
//             its bind positions.
//   mesh      every primitive of every mesh node. A skinned node's: raw
//             POSITION values (the node's own transform ignored, as glTF says).
//             A node without a skin's (a rigid part, listed in rigid_parts):
//             positions mapped by its bone's bind pose, weight 1 on that bone,
//             so it moves exactly with the node's global transform (a mesh
//             node that is a joint follows that joint's first bone). Strips
//             and fans become triangles; points and lines are refused. N: the
//             file's NORMAL, else computed.
//   skin      all JOINTS_n/WEIGHTS_n sets, up to kMaxInfluences per vertex,
//             renormalised (renormalised_vertices counts sums off 1 by > 1e-3)
//   clips     one per animation, named after it or "animation<i>", spanning
//             the earliest to the latest key of its channels; its "weights"
//             channels become the clip's morph channels
//   unkept    what the file holds that Kinema reads past (gltf_unkept.h)
//   ik_effectors  the leaf bones
//   materials every material's base colour factor (linear RGBA in [0, 1]) and
//             texture (pbrMetallicRoughness); face_material gives each face its
//             primitive's material (-1 for none; empty when the file has no
//             materials); UV the TEXCOORD_0 values (0 where a primitive has
//             none; empty when none has). textures: one per glTF texture a
//             base colour names, its image (PNG or JPEG: a buffer view, a data
//             URI, or a file in the model's folder) with its header read and
//             its size limits checked here, and its pixels decoded by
//             decode_image.h on first use (Texture::rgba), with the sampler's
//             wrap and filter modes;
//             a texture whose image only an extension gives (basisu, webp)
//             leaves its material with the factor alone.
//
// Inputs:
//   path  the .gltf or .glb file
// Outputs:
//   returns  the model (W empty; influences in skin)
// Throws kinema::Error(path, place, problem) for every malformed input, place
// naming the glTF object ("accessors[7]", "skins[0].joints[3]"): an accessor or
// buffer view out of its bounds, a wrong type or component type, a non-finite
// number, a joint index past its skin, a negative weight, node indices out of
// range, a node with two parents or on a parent cycle, a singular or
// non-affine inverse bind matrix, a rigid mesh whose node (or nearest bone
// ancestor) has a singular rest transform, key times not strictly increasing, a value
// count not matching the times, external files outside the file's folder,
// a required extension other than appearance-only ones (materials, textures,
// lights), a material, texture, image or sampler index out of range, a
// base colour factor outside [0, 1], a base colour texture read through a set
// other than TEXCOORD_0 or on a primitive without TEXCOORD_0, an image that is
// missing, not PNG or JPEG, too large or corrupt, and whatever tinygltf
// refuses (its message included).
#include <string>

#include "kinema/runtime/model.h"

namespace kinema {

Model load_gltf(const std::string& path);

// The same for a GLB made in memory for the file at `path` (an importer's
// output, load_assimp.h), under the same rules; errors name `path`.
Model load_gltf_glb(const std::string& path, std::string glb);

}  // namespace kinema
