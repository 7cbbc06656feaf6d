#include "arguments.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace kinema::cli {

std::optional<std::string> Arguments::value(const std::string& option) const {
  const auto it = values.find(option);
  if (it == values.end()) return std::nullopt;
  return it->second.back();
}

const std::vector<std::string>& Arguments::all(const std::string& option) const {
  static const std::vector<std::string> none;
  const auto it = values.find(option);
  return it == values.end() ? none : it->second;
}

double Arguments::number(const std::string& option, double fallback) const {
  const auto text = value(option);
  if (!text) return fallback;
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(text->c_str(), &end);
  if (text->empty() || *end != '\0' || errno == ERANGE || !std::isfinite(parsed))
    throw UsageError(option + " expects a finite number, got \"" + *text + "\"");
  return parsed;
}

int Arguments::integer(const std::string& option, int fallback) const {
  const auto text = value(option);
  if (!text) return fallback;
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0' || errno == ERANGE || parsed < -2147483647L || parsed > 2147483647L)
    throw UsageError(option + " expects an integer, got \"" + *text + "\"");
  return static_cast<int>(parsed);
}

Arguments parse_arguments(const std::vector<std::string>& args, const std::set<std::string>& with_value,
                          const std::set<std::string>& flags) {
  Arguments parsed;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.size() < 2 || arg.compare(0, 2, "--") != 0 || arg == "--") {
      parsed.positional.push_back(arg);
      continue;
    }
    // --name=value is accepted as well as --name value.
    const size_t equals = arg.find('=');
    const std::string name = arg.substr(0, equals);
    if (with_value.count(name)) {
      if (equals != std::string::npos) {
        parsed.values[name].push_back(arg.substr(equals + 1));
      } else {
        if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
        parsed.values[name].push_back(args[++i]);
      }
    } else if (flags.count(name) || name == "--help") {
      if (equals != std::string::npos) throw UsageError(name + " takes no value");
      parsed.flags.insert(name);
    } else {
      throw UsageError("unknown option " + name);
    }
  }
  return parsed;
}

}  // namespace kinema::cli
