#include "editor/script/script_parse.h"

#include <cmath>
#include <map>
#include <sstream>

#include "kinema/runtime/error.h"

namespace kinema::editor {

namespace {

// verb -> (least, most) argument count
const std::map<std::string, std::pair<int, int>>& verbs() {
  static const std::map<std::string, std::pair<int, int>> table = {
      {"wait-frames", {1, 1}}, {"scrub", {1, 1}}, {"step", {1, 1}}, {"play", {0, 0}}, {"pause", {0, 0}},
      {"jump-start", {0, 0}}, {"jump-end", {0, 0}}, {"select", {1, 1}}, {"set-angles", {4, 4}},
      {"set-limits", {7, 7}}, {"lock", {2, 2}}, {"free", {2, 2}}, {"reset-bone", {1, 1}}, {"reset-pose", {0, 0}},
      {"key-selected", {0, 0}}, {"key-all", {0, 0}}, {"key-ik", {0, 0}}, {"select-key", {2, 3}},
      {"clear-keys", {0, 0}}, {"delete-keys", {0, 0}}, {"move-keys", {1, 1}}, {"interpolation", {2, 2}},
      {"clip-length", {1, 1}}, {"copy-pose", {0, 0}}, {"paste-pose", {0, 0}}, {"add-target", {1, 1}},
      {"remove-target", {1, 1}}, {"pin-target", {2, 2}}, {"orient-target", {2, 2}},
      {"pole-target", {2, 2}}, {"chain-target", {2, 2}}, {"weight-target", {3, 3}}, {"drag-target", {4, 5}}, {"solver", {1, 2}},
      {"undo", {0, 0}}, {"redo", {0, 0}}, {"save", {1, 1}}, {"open", {1, 1}}, {"camera", {3, 3}},
      {"frame-all", {0, 0}}, {"frame-selected", {0, 0}}, {"display", {2, 2}}, {"clip", {1, 1}},
      {"add-clip", {1, 2}}, {"rename-clip", {2, 2}}, {"duplicate-clip", {2, 2}}, {"delete-clip", {1, 1}},
      {"bake", {0, 0}}, {"export", {1, 1}}, {"screenshot", {1, 1}}, {"quit", {0, 0}},
      {"playblast", {1, 1}},
      // The timeline's habits.
      {"next-key", {0, 0}}, {"prev-key", {0, 0}}, {"preview-range", {2, 2}}, {"clear-preview", {0, 0}},
      {"add-marker", {0, 1}}, {"rename-marker", {2, 2}}, {"move-marker", {2, 2}}, {"delete-marker", {1, 1}},
      {"autokey", {1, 1}},
      // Weight painting: the mode, and the brush (mode, falloff, radius, strength, value, lock, unlock).
      {"paint", {1, 1}}, {"brush", {2, 2}},
      // Skeleton editing: the mode.
      {"edit-skeleton", {1, 1}},
      // Morph targets.
      {"set-morph", {3, 3}}, {"key-morph", {2, 2}}, {"unkey-morph", {2, 2}}};
  return table;
}

}  // namespace

double script_number(const ScriptStep& step, std::size_t i, const std::string& file) {
  try {
    std::size_t used = 0;
    const double v = std::stod(step.args.at(i), &used);
    if (used == step.args[i].size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw Error(file, "line " + std::to_string(step.line), "\"" + step.args.at(i) + "\" is not a number");
}

int script_integer(const ScriptStep& step, std::size_t i, const std::string& file) {
  const double v = script_number(step, i, file);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw Error(file, "line " + std::to_string(step.line), "\"" + step.args[i] + "\" is not an integer");
  return static_cast<int>(v);
}

bool script_on_off(const ScriptStep& step, std::size_t i, const std::string& file) {
  if (step.args.at(i) == "on") return true;
  if (step.args.at(i) == "off") return false;
  throw Error(file, "line " + std::to_string(step.line), "expected on or off, not \"" + step.args[i] + "\"");
}

std::vector<ScriptStep> parse_script(const std::string& text, const std::string& file) {
  std::vector<ScriptStep> steps;
  std::istringstream lines(text);
  std::string line;
  for (int number_of_line = 1; std::getline(lines, line); ++number_of_line) {
    std::istringstream words(line);
    ScriptStep step;
    step.line = number_of_line;
    if (!(words >> step.verb) || step.verb[0] == '#') continue;
    for (std::string w; words >> w;) step.args.push_back(w);
    const auto it = verbs().find(step.verb);
    if (it == verbs().end()) throw Error(file, "line " + std::to_string(number_of_line), "unknown action \"" + step.verb + "\"");
    const int n = static_cast<int>(step.args.size());
    if (n < it->second.first || n > it->second.second)
      throw Error(file, "line " + std::to_string(number_of_line),
                  "\"" + step.verb + "\" takes " + std::to_string(it->second.first) +
                      (it->second.second != it->second.first ? " to " + std::to_string(it->second.second) : "") +
                      " arguments, not " + std::to_string(n));
    // Numbers are checked now so a typo fails before the window opens.
    for (std::size_t i = 0; i < step.args.size(); ++i) {
      const std::string& a = step.args[i];
      const bool textual = step.verb == "save" || step.verb == "open" || step.verb == "screenshot" ||
                           step.verb == "export" || step.verb == "playblast" || step.verb == "clip" || (step.verb == "add-clip" && i == 0) ||
                           ((step.verb == "rename-clip" || step.verb == "duplicate-clip") && i == 1) ||
                           (step.verb == "interpolation" && i == 1) || step.verb == "display" ||
                           (step.verb == "solver" && i == 0) ||
                           ((step.verb == "pin-target" || step.verb == "orient-target" || step.verb == "pole-target") && i == 1) ||
                           (step.verb == "select-key" && i == 2) || step.verb == "add-marker" ||
                           step.verb == "rename-marker" || step.verb == "delete-marker" ||
                           (step.verb == "move-marker" && i == 0) || step.verb == "autokey" || step.verb == "paint" || step.verb == "edit-skeleton" || (step.verb == "brush" && (i == 0 || step.args[0] == "mode" || step.args[0] == "falloff" || step.args[0] == "mirror")) ||
                           ((step.verb == "set-morph" || step.verb == "key-morph" || step.verb == "unkey-morph") && i < 2);
      if (!textual) script_number(step, i, file);
      if (step.verb == "select-key" && i == 2 && a != "add")
        throw Error(file, "line " + std::to_string(number_of_line), "the third argument of select-key is \"add\"");
    }
    steps.push_back(std::move(step));
  }
  return steps;
}

}  // namespace kinema::editor
