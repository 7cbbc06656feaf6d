#pragma once
// Compresses a glTF document's buffer views with EXT_meshopt_compression,
// for `kinema export --compress meshopt`. meshoptimizer's codecs run without
// a filter and on the data as it is (no quantization), so every byte decodes
// back exactly: the file is smaller (typically by half) and poses as the
// plain one to the last bit.
//   - index views (UNSIGNED_SHORT or UNSIGNED_INT): the INDICES codec (the
//     TRIANGLES one may rotate a triangle's corners, which is not lossless)
//   - any other view read by accessors whose elements are a multiple of 4
//     bytes, tightly packed or at a stride that is: ATTRIBUTES, one element
//     (or stride) per vertex
//   - images (compressed already) and views the codecs cannot take (1- or
//     2-byte elements, a length that is not a whole number of elements) stay
//     as they are
//
// Inputs:
//   doc, bin   a glTF document whose views all lie in buffer 0, `bin`
// Outputs:
//   doc, bin   buffer 0 (`bin`) holds the compressed streams and the views
//              left as they were; the compressed views lie in buffer 1, the
//              fallback, which holds no bytes; the extension is used and
//              required (a reader without it cannot read the meshes).
//              doc["buffers"] is set, buffer 0 without its uri.
#include <nlohmann/json.hpp>
#include <string>

namespace kinema {

void compress_meshopt(nlohmann::json& doc, std::string& bin);

}  // namespace kinema
