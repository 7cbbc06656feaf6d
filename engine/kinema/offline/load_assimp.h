#pragma once
// Reads what animators are handed in formats other than glTF: FBX (binary
// and ASCII), Collada (.dae), BVH motion capture, OBJ and PLY, through
// Assimp (Debian's libassimp 5.2). Assimp's scene becomes the glTF 2.0
// document it stands for, which load_gltf_glb reads under every glTF rule,
// so skins, clips, rigid parts and materials work as they do for glTF:
//   - nodes keep their names and local matrices; each mesh goes on a child
//     of its node (a mesh with bones is skinned, with one joint per bone,
//     its offset matrix the inverse bind matrix; a mesh without is a rigid
//     part of its node, ready to be rigged)
//   - every animation (an FBX take or stack) is a clip of the same name, its
//     keys LINEAR at ticks / ticks-per-second (25 when the file says none)
//   - FBX blend shapes are morph targets, one per channel, named as the
//     channels, and their animation the mesh's "weights" channel (Assimp 5.2
//     gives an in-between shape without its weight, so a channel keeps only
//     its full shape, and a channel's own weight only where it has
//     in-betweens: other targets start at 0). Assimp 5.2 skips a Collada
//     mesh under a morph controller and draws the nodes instead: that
//     drawing (an incomplete scene's mesh) is not taken for the file's, and
//     what Assimp logs that it skips is named in Model::unkept (and in the
//     error, when nothing is left to show).
//   - a file with a skeleton and no mesh (BVH) gets one drawn: each bone an
//     octahedron from its joint to each child joint, weighted to it, so that
//     posing it shows the file's motion
//   - materials: the diffuse (or base) colour and its texture, embedded or
//     found beside the file
//   - FBX pivots are baked into the nodes (AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS
//     off), so no $AssimpFbx$ helper nodes appear as bones
//   - Model::read_notes names the importer and the file's unit scale and up
//     axis (kept as the file has them); Model::unkept names what is not read:
//     in-between shapes, vertex colours, extra UV sets, cameras, lights, textures
//     not found, faces that are not triangles
//
// Untrusted input: Assimp has crashed on malformed files before, so it runs
// in a child process (fork), which hands back the document or an error; a
// child that dies gives kinema::Error(path, "", "Assimp crashed reading it
// ..."), never a crash of the caller (the editor). The child has time_limit
// (120 s by default) and 16 GiB of address space (none under
// AddressSanitizer), then it is killed and the caller gets an error; it also
// dies with its caller (a Ctrl+C, or a fuzzer's own timeout, leaves no
// importer running: Assimp 5.2 loops forever on some malformed PLY files). Assimp opens other files (an OBJ's .mtl,
// textures) only inside the file's folder, and the file itself is under
// read_file's size limit.
//
// Inputs:
//   path        a .fbx, .dae, .bvh, .obj or .ply file
//   time_limit  how long the importer may take (the fuzz target gives it less
//               than libFuzzer's own limit)
// Outputs:
//   returns  the model, format "fbx", "dae", "bvh", "obj" or "ply"
// Throws kinema::Error(path, place, problem) for what Assimp refuses (its
// message), for what the glTF reader then refuses, and for a crash.
#include <chrono>
#include <string>

#include "kinema/runtime/model.h"

namespace kinema {

bool assimp_reads(const std::string& extension);  // ".fbx" and the others above, lower case

Model load_assimp(const std::string& path, std::chrono::milliseconds time_limit = std::chrono::seconds(120));

}  // namespace kinema
