#include "kinema/offline/parse_json.h"

#include <algorithm>

#include "kinema/offline/json_limits.h"
#include "kinema/runtime/error.h"

namespace kinema {
namespace {

// The parser's own words, without its "[json.exception.kind.N] " prefix.
std::string words_of(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  const std::size_t start = what.find("] ");
  return "not valid JSON: " + (start == std::string::npos ? what : what.substr(start + 2));
}

std::string line_of(const std::string& text, std::size_t byte) {
  const std::size_t end = std::min(byte, text.size());
  return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

}  // namespace

nlohmann::json parse_json(const std::string& path, const std::string& text) {
  check_json_limits(path, text);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(path, "byte " + std::to_string(e.byte), words_of(e));
  } catch (const nlohmann::json::exception& e) {
    // Number overflow ("1e999") carries no position: find the literal it quotes.
    const std::string what = e.what();
    const std::size_t open = what.find('\''), close = what.rfind('\'');
    std::string place;
    if (open != std::string::npos && close > open) {
      const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string::npos) place = "line " + line_of(text, at);
    }
    throw Error(path, place, words_of(e));
  }
}

}  // namespace kinema
