#include "kinema/offline/json_limits.h"

#include "kinema/runtime/error.h"

namespace kinema {

void check_json_limits(const std::string& path, std::string_view text, std::size_t max_depth,
                       std::size_t max_values) {
  std::size_t depth = 0, values = 1;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;  // the escaped character cannot end the string
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{' || c == ',') {
      if (c != ',' && ++depth > max_depth)
        throw Error(path, "byte " + std::to_string(i), "JSON nests deeper than " + std::to_string(max_depth) + " levels");
      if (++values > max_values)
        throw Error(path, "byte " + std::to_string(i), "JSON holds more than " + std::to_string(max_values) + " values");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace kinema
