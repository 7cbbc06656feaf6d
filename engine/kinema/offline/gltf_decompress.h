#pragma once
// Turns a glTF file that uses mesh compression into the plain glTF it
// stands for, before tinygltf reads it (tinygltf knows neither extension and
// refuses such files for the accessors they leave without data):
//   - EXT_meshopt_compression: each compressed buffer view is decoded
//     (meshoptimizer's vertex, index and sequence codecs, then its octahedral,
//     quaternion or exponential filter) into the bytes it stands for; the
//     fallback buffers, which hold no data, are dropped
//   - KHR_draco_mesh_compression: each compressed primitive is decoded
//     (Draco) and its indices and attribute accessors get buffer views of
//     the decoded values, in the component types the accessors declare
//   - both extensions leave extensionsUsed and extensionsRequired
// Everything else in the file is kept as it is, so the result reads as the
// file does in any viewer that decodes it.
//
// Untrusted input: buffers are found under gltf_document.h's path and size
// rules; a view is decoded only into the byte length its own fallback view
// declares, at most 64 times its stream (what meshopt's codecs can give),
// and the decoded total stays under kMaxInputBytes; every count, stride,
// mode and filter is checked before a decoder sees it. Draco sizes its
// decoding by its own stream's header (libFuzzer keeps it under 1 GiB).
//
// Inputs:
//   file      the glTF file's path, for errors and for its external buffers
//   json      its JSON text (a .glb's JSON chunk)
//   glb_bin   a .glb's BIN chunk, or empty
// Outputs:
//   uses_mesh_compression  whether the JSON names either extension (a cheap
//                          test: files without them are not parsed twice)
//   decompress_gltf        the plain file: JSON that names one buffer, the
//                          GLB BIN chunk, whose bytes `bin` holds (every
//                          buffer of the file, then the decoded data), and
//                          which of the two extensions it decoded
// Throws kinema::Error(file, place, problem) for every rule broken and every
// stream a decoder refuses.
#include <string>
#include <string_view>
#include <vector>

namespace kinema {

bool uses_mesh_compression(std::string_view json);

struct PlainGltf {
  std::string json;
  std::string bin;
  std::vector<std::string> decoded;  // the extensions the file used, of the two
};

PlainGltf decompress_gltf(const std::string& file, std::string_view json, std::string_view glb_bin);

}  // namespace kinema
