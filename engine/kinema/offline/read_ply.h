#pragma once
// Reads a triangle mesh from a PLY file: ascii, binary_little_endian or
// binary_big_endian, elements and properties in any order. Other elements and
// properties (list ones included) are skipped; polygons are fan-triangulated.
//
// Inputs:
//   path   the .ply file (read whole, up to kMaxInputBytes)
//   bytes  (parse_ply) the file's content; path then only names it in errors
// Outputs:
//   V  #V×3 vertex positions from the "vertex" element's x, y, z (any numeric type)
//   F  #F×3 triangles, 0-based, from the "face" element's list property
//      vertex_indices (or vertex_index); 0×3 when there is no face element
// Throws kinema::Error naming the file and the place ("header line N",
// "vertex K", "face K") on: a missing "ply" or format line, an unknown format
// or type, a truncated header, a header not ended within its first MiB (read
// before the rest of the file), more elements than the bytes left can hold
// (checked before allocating), more than 1e9 of anything, truncated data,
// non-numeric ascii tokens, non-finite coordinates, faces with fewer than 3
// vertices and vertex indices out of range.
#include <Eigen/Core>
#include <string>

namespace kinema {

void read_ply(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F);

void parse_ply(const std::string& path, const std::string& bytes, Eigen::MatrixXd& V,
               Eigen::MatrixXi& F);

}  // namespace kinema
