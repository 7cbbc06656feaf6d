#pragma once
// The grammar of an editor script (script.h lists its actions): lines split
// into a verb and its arguments, every count and number checked up front.
// Kept apart from the runner so it needs no session, window or GPU.
//
// parse_script   the steps of `text`, blank lines and # comments skipped
// script_number, script_integer, script_on_off
//                argument i of a step as a finite number, an integer within
//                ±1e9, or on/off
// All throw kinema::Error naming `file` and the line.
#include <cstddef>
#include <string>
#include <vector>

namespace kinema::editor {

struct ScriptStep {
  int line = 0;
  std::string verb;
  std::vector<std::string> args;
};

std::vector<ScriptStep> parse_script(const std::string& text, const std::string& file);

double script_number(const ScriptStep& step, std::size_t i, const std::string& file);
int script_integer(const ScriptStep& step, std::size_t i, const std::string& file);
bool script_on_off(const ScriptStep& step, std::size_t i, const std::string& file);

}  // namespace kinema::editor
