#pragma once
// Bounds on a JSON text's shape, checked in one pass before any JSON parser
// sees it, so a hostile file fails fast and small:
//   depth   how deeply arrays and objects nest. nlohmann::json parses without
//           recursion, but tinygltf turns "extras" and "extensions" into its
//           own values recursively, and copying or printing a parsed tree
//           recurses too: a text nesting 10^6 deep would overflow the stack.
//   values  how many values it holds (counted as commas and opening
//           brackets). A parsed value costs nlohmann::json 16 bytes and more,
//           so 10^7 of them (a .kinema claiming 10^7 keys) would take seconds
//           and gigabytes before any field could be checked.
// No Kinema file comes near either bound: the default scene nests 6 deep (its
// document 8) and holds under a thousand values; a clip at the .kinema
// reader's limit of 10^6 keys holds 6·10^6.
//
// Inputs:
//   path        names the file in errors
//   text        the JSON text (not itself validated: brackets and commas in
//               strings, escaped quotes included, are skipped; the parser
//               checks the rest)
//   max_depth   the deepest nesting allowed
//   max_values  the most values allowed
// Throws kinema::Error(path, "byte N", ...) at the first bracket deeper than
// max_depth or the first value past max_values. Linear in the text, no
// allocation.
#include <cstddef>
#include <string>
#include <string_view>

namespace kinema {

constexpr std::size_t kMaxJsonDepth = 256;
constexpr std::size_t kMaxJsonValues = 8'000'000;

void check_json_limits(const std::string& path, std::string_view text, std::size_t max_depth = kMaxJsonDepth,
                       std::size_t max_values = kMaxJsonValues);

}  // namespace kinema
