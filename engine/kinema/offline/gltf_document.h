#pragma once
// Parses a glTF 2.0 file (.gltf or .glb, told apart by the GLB magic) with
// tinygltf, safely for untrusted files:
//   - the file and every external buffer or image go through read_file's size
//     limit (a .gltf, being JSON text, a lower one of 256 MiB; json_limits.h's
//     depth and value bounds apply to its JSON, a .glb's JSON chunk too);
//     external URIs go through resolve_relative, so an absolute path or one
//     leaving the file's folder is an error (images too)
//   - a .glb's header and chunk lengths are checked against the file size
//     before tinygltf sees it
//   - images are not decoded here: each keeps its encoded bytes (as_is), for
//     the textures load_gltf makes of the ones a material uses, which decode
//     on first use (decode_image.h, Texture::rgba)
//   - Draco and meshopt mesh compression are decoded first
//     (gltf_decompress.h): the model is the file's plain version
//
// Inputs:
//   path     the .gltf or .glb file
// Outputs:
//   returns  the parsed document with its buffers loaded; nothing in it is
//            validated beyond what tinygltf itself checks
//   decoded    (when given) the mesh compression extensions decoded
//   json_text  (when given) the JSON the model was parsed from, exactly as
//              stored (a .glb's JSON chunk), or for a file with mesh
//              compression that of its plain version: what export edits
//              when it writes a glTF source back
// Throws kinema::Error(path, place, problem), with tinygltf's own error and
// warning text in problem when it refuses the file.
#include <string>
#include <tiny_gltf.h>
#include <vector>

namespace kinema {

tinygltf::Model parse_gltf_document(const std::string& path, std::vector<std::string>* decoded = nullptr,
                                    std::string* json_text = nullptr);

// The same for a GLB made in memory for the file at `path` (an importer's
// output, load_assimp.h): errors name `path`, and URIs resolve beside it
// under the same rules.
tinygltf::Model parse_gltf_glb(const std::string& path, std::string glb);

}  // namespace kinema
