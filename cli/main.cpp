// kinema: the command line. Each subcommand lives in cmd_<name>.cpp.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>

#include "command.h"
#include "kinema/runtime/error.h"
#include "kinema/version.h"

namespace kinema::cli {

std::vector<Command>& registered_commands() {
  static std::vector<Command> commands;
  return commands;
}

}  // namespace kinema::cli

namespace {

void print_overview(std::ostream& out) {
  auto commands = kinema::cli::registered_commands();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  out << "Kinema: rig posing and animation with GPU skinning.\n\n"
         "usage: kinema <command> [options]\n\ncommands:\n";
  for (const auto& command : commands) {
    out << "  " << command.name << std::string(command.name.size() < 8 ? 8 - command.name.size() : 1, ' ')
        << command.summary << "\n";
  }
  out << "\nkinema <command> --help describes one command; kinema --version prints the version.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "kinema " << KINEMA_VERSION << "\n";
    return 0;
  }
  const auto& commands = kinema::cli::registered_commands();
  const auto command = std::find_if(commands.begin(), commands.end(),
                                    [&](const auto& c) { return c.name == args[0]; });
  if (command == commands.end()) {
    std::cerr << "kinema: error: unknown command \"" << args[0] << "\" (see kinema --help)\n";
    return 2;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (std::find(rest.begin(), rest.end(), "--help") != rest.end()) {
    std::cout << command->help;
    return 0;
  }
  try {
    return command->run(rest);
  } catch (const kinema::cli::UsageError& e) {
    std::cerr << "kinema: error: " << e.what() << " (see kinema " << command->name << " --help)\n";
    return 2;
  } catch (const kinema::Error& e) {
    std::cerr << "kinema: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "kinema: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "kinema: error: " << e.what() << "\n";
    return 1;
  }
}
