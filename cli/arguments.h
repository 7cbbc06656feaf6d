#pragma once
// Parsing a subcommand's arguments: positional files and --options.
//
// Every option a command accepts is declared up front, with or without a
// value; anything else is a UsageError. Repeated options (--target) keep all
// their values in order.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "command.h"

namespace kinema::cli {

struct Arguments {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;  // option -> values given
  std::set<std::string> flags;                             // options without a value

  bool has(const std::string& option) const { return values.count(option) || flags.count(option); }
  std::optional<std::string> value(const std::string& option) const;  // the last one given
  const std::vector<std::string>& all(const std::string& option) const;

  // Typed values; a malformed number is a UsageError naming the option.
  double number(const std::string& option, double fallback) const;
  int integer(const std::string& option, int fallback) const;
};

// with_value: options that take a value ("--time"); flags: options that don't ("--gpu").
// "--help" is always a flag.
Arguments parse_arguments(const std::vector<std::string>& args, const std::set<std::string>& with_value,
                          const std::set<std::string>& flags);

}  // namespace kinema::cli
