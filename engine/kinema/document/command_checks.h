#pragma once
// What the document's command files share (commands.cpp, skeleton_commands.cpp):
// the error a refused command throws, and the bone check. Internal to the
// document library.
#include <string>

#include "kinema/document/document.h"

namespace kinema::command_checks {

// Throws kinema::Error("edit", command, problem): the command changes nothing.
[[noreturn]] void reject(const std::string& command, const std::string& problem);

// Rejects a bone index the skeleton does not have.
void check_bone(const DocumentState& s, int bone, const std::string& command);

}  // namespace kinema::command_checks
