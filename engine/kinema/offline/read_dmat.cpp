#include "kinema/offline/read_dmat.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

class Tokens {
 public:
  explicit Tokens(const std::string& bytes) : bytes_(bytes) {}

  // Returns false at the end of the file.
  bool next(std::string_view& token) {
    while (offset_ < bytes_.size() && is_space(bytes_[offset_])) ++offset_;
    if (offset_ == bytes_.size()) return false;
    const std::size_t start = offset_;
    while (offset_ < bytes_.size() && !is_space(bytes_[offset_])) ++offset_;
    token = std::string_view(bytes_).substr(start, offset_ - start);
    return true;
  }

  std::size_t bytes_left() const { return bytes_.size() - offset_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

  const std::string& bytes_;
  std::size_t offset_ = 0;
};

std::uint64_t header_number(const std::string& path, Tokens& tokens, const char* what) {
  std::string_view token;
  if (!tokens.next(token)) throw Error(path, "header", std::string("missing the ") + what + " count");
  std::uint64_t value = 0;
  const auto [rest, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || rest != token.data() + token.size())
    throw Error(path, "header",
                std::string("the ") + what + " count \"" + std::string(token) +
                    "\" is not a non-negative integer (expected \"cols rows\")");
  return value;
}

}  // namespace

void read_dmat(const std::string& path, Eigen::MatrixXd& W) { parse_dmat(path, read_file(path), W); }

void parse_dmat(const std::string& path, const std::string& bytes, Eigen::MatrixXd& W) {
  Tokens tokens(bytes);
  const std::uint64_t cols = header_number(path, tokens, "column");
  const std::uint64_t rows = header_number(path, tokens, "row");
  // Every value takes a character and a separator (the last one may lack it).
  const std::uint64_t room = (tokens.bytes_left() + 1) / 2;
  if ((cols > 0 && rows > room / cols) || (cols == 0 && rows > room) || (rows == 0 && cols > room))
    throw Error(path, "header",
                std::to_string(cols) + " columns × " + std::to_string(rows) +
                    " rows is more values than the file's " + std::to_string(bytes.size()) +
                    " bytes can hold");
  W.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (Eigen::Index c = 0; c < W.cols(); ++c) {
    for (Eigen::Index r = 0; r < W.rows(); ++r) {
      // Built only on error: this loop runs once per weight.
      auto place = [r, c] { return "row " + std::to_string(r) + ", column " + std::to_string(c); };
      std::string_view token;
      if (!tokens.next(token))
        throw Error(path, place(),
                    "the file ends after " + std::to_string(c * W.rows() + r) + " of " +
                        std::to_string(rows * cols) + " values");
      double value = 0.0;
      const auto [rest, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (ec != std::errc() || rest != token.data() + token.size())
        throw Error(path, place(), "\"" + std::string(token) + "\" is not a number");
      if (!std::isfinite(value)) throw Error(path, place(), "weight is not a finite number");
      W(r, c) = value;
    }
  }
  std::string_view extra;
  if (tokens.next(extra))
    throw Error(path, "after row " + std::to_string(rows ? rows - 1 : 0) + ", column " +
                          std::to_string(cols ? cols - 1 : 0),
                "more values than the header's " + std::to_string(cols) + " columns × " +
                    std::to_string(rows) + " rows");
}

}  // namespace kinema
