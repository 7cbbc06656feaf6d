#pragma once
// A JSON file's text parsed, after json_limits.h's bounds on its shape: what
// every reader of Kinema's JSON files (course rigs, documents, bone maps,
// pose angles) parses with, so that each names a bad file the same way.
//
// Inputs:
//   path  names the file in errors
//   text  its contents
// Outputs:
//   returns  the parsed value
// Throws kinema::Error(path, place, "not valid JSON: " + the parser's words),
// the place being "byte N" for a syntax error ("parse error at line L,
// column C: ..."), or the line of a number too large for a double ("1e999"),
// and json_limits.h's errors for a text past its bounds.
#include <nlohmann/json.hpp>
#include <string>

namespace kinema {

nlohmann::json parse_json(const std::string& path, const std::string& text);

}  // namespace kinema
