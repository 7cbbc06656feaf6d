#pragma once
// Subcommands of the `kinema` binary. Each lives in its own cmd_<name>.cpp and
// registers itself with a static KINEMA_COMMAND(...) so that main.cpp needs no
// list of them.
//
// A command's run() gets the arguments after its name. It throws
// kinema::Error for problems with files (exit 1) and UsageError for bad
// arguments (exit 2); main() prints both as "kinema: error: ...".
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace kinema::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Command {
  std::string name;
  std::string summary;  // one line for `kinema --help`
  std::string help;     // full text for `kinema NAME --help`
  std::function<int(const std::vector<std::string>& args)> run;
};

std::vector<Command>& registered_commands();

struct CommandRegistration {
  explicit CommandRegistration(Command command) { registered_commands().push_back(std::move(command)); }
};

}  // namespace kinema::cli

#define KINEMA_CONCAT_INNER(a, b) a##b
#define KINEMA_CONCAT(a, b) KINEMA_CONCAT_INNER(a, b)
#define KINEMA_COMMAND(...) \
  static const ::kinema::cli::CommandRegistration KINEMA_CONCAT(kinema_command_, __LINE__){::kinema::cli::Command{__VA_ARGS__}}
