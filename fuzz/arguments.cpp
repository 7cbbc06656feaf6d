// The command line's argument parser: the input is a command line, one
// argument per line, parsed with the options of `kinema pose`-like commands
// (some with values, some flags); every value given is then read as a number
// and as an integer, as commands do.
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "arguments.h"
#include "command.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) args.push_back(line);
  try {
    const kinema::cli::Arguments a = kinema::cli::parse_arguments(
        args, {"--time", "--frames", "--out", "--target", "--angles", "--clip"}, {"--gpu", "--json", "--dqs"});
    for (const auto& [option, values] : a.values) {
      (void)a.all(option);
      (void)a.value(option);
      try {
        (void)a.number(option, 0.0);
      } catch (const kinema::cli::UsageError&) {
      }
      (void)a.integer(option, 0);
    }
  } catch (const kinema::cli::UsageError&) {
  }
  return 0;
}
