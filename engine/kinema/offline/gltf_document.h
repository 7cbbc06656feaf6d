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
//     load_gltf to decode the ones a material uses (decode_image.h)
//   - Draco and meshopt mesh compression are decoded first
//     (gltf_decompress.h): the model is the file's plain version
//
// Inputs:
//   path     the .gltf or .glb file
// Outputs:
//   returns  the parsed document with its buffers loaded; nothing in it is
//            validated beyond what tinygltf itself checks
//   decoded  (when given) the mesh compression extensions decoded
// Throws kinema::Error(path, place, problem), with tinygltf's own error and
// warning text in problem when it refuses the file.
#include <string>
#include <tiny_gltf.h>
#include <vector>

namespace kinema {

tinygltf::Model parse_gltf_document(const std::string& path, std::vector<std::string>* decoded = nullptr);

// The same for a GLB made in memory for the file at `path` (an importer's
// output, load_assimp.h): errors name `path`, and URIs resolve beside it
// under the same rules.
tinygltf::Model parse_gltf_glb(const std::string& path, std::string glb);

// The file's JSON text exactly as stored (a .glb's JSON chunk), under the same
// size, layout and JSON limits as parse_gltf_document: what export edits when
// it writes a glTF source back. A file with mesh compression gives the JSON
// of its plain version, which the model parse_gltf_document gives describes,
// and `decoded` (when given) names the extensions that were decoded.
std::string read_gltf_json(const std::string& path, std::vector<std::string>* decoded = nullptr);

}  // namespace kinema
