#pragma once
// Reads a skinning-weight matrix from an ASCII .dmat file (libigl's format):
// a header "cols rows", then cols·rows values column by column.
//
// Inputs:
//   path   the .dmat file (read whole, up to kMaxInputBytes)
//   bytes  (parse_dmat) the file's content; path then only names it in errors
// Outputs:
//   W  rows×cols matrix of weights
// Throws kinema::Error naming the file and the place ("header", "row r,
// column c") on: a header that is not two non-negative integers, a size the
// file's bytes cannot hold (checked before allocating), too few or too many
// values, non-numeric tokens, NaN or infinite values. Negative weights are
// valid (SPEC §1: weight solvers leave small negatives).
#include <Eigen/Core>
#include <string>

namespace kinema {

void read_dmat(const std::string& path, Eigen::MatrixXd& W);

void parse_dmat(const std::string& path, const std::string& bytes, Eigen::MatrixXd& W);

}  // namespace kinema
