// Editor scripts (kinema edit --script): the input is the script's text.
#include <cstddef>
#include <cstdint>

#include "editor/script/script_parse.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    kinema::editor::parse_script(std::string(reinterpret_cast<const char*>(data), size), "fuzz.txt");
  } catch (const kinema::Error&) {
  }
  return 0;
}
