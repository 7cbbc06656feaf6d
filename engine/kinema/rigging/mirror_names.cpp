#include "kinema/rigging/mirror_names.h"

#include <cctype>

#include "kinema/runtime/bone_named.h"

namespace kinema {
namespace {

bool separator(char c) { return c == '.' || c == '_' || c == '-' || c == ' '; }

char swapped_side(char c) {
  switch (c) {
    case 'L': return 'R';
    case 'R': return 'L';
    case 'l': return 'r';
    case 'r': return 'l';
  }
  return 0;
}

// "Left" <-> "Right" in the case the name writes it.
std::string swapped_word(const std::string& word) {
  const bool upper = std::isupper(static_cast<unsigned char>(word[0])) != 0;
  const bool all_upper = upper && std::isupper(static_cast<unsigned char>(word[1])) != 0;
  const bool left = std::tolower(static_cast<unsigned char>(word[0])) == 'l';
  std::string out = left ? "right" : "left";
  if (all_upper)
    for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  else if (upper)
    out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

std::string mirrored_unnumbered(const std::string& name) {
  const std::size_t n = name.size();
  if (n >= 3 && separator(name[n - 2]) && swapped_side(name[n - 1])) {
    std::string out = name;
    out[n - 1] = swapped_side(name[n - 1]);
    return out;
  }
  if (n >= 3 && separator(name[1]) && swapped_side(name[0])) {
    std::string out = name;
    out[0] = swapped_side(name[0]);
    return out;
  }
  std::string lower = name;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"left", "right"}) {
    const std::size_t at = lower.find(word);
    if (at == std::string::npos) continue;
    const std::size_t length = std::string(word).size();
    return name.substr(0, at) + swapped_word(name.substr(at, length)) + name.substr(at + length);
  }
  return name;
}

}  // namespace

std::string mirrored_name(const std::string& full_name) {
  // A number Blender adds to a copy ("hand.L.001") stays after the side.
  std::size_t end = full_name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(full_name[end - 1]))) --end;
  const bool numbered = end < full_name.size() && end > 1 && full_name[end - 1] == '.';
  const std::string name = numbered ? full_name.substr(0, end - 1) : full_name;
  const std::string number = numbered ? full_name.substr(end - 1) : "";
  return mirrored_unnumbered(name) + number;
}

Side side_of(const std::string& name) {
  const std::string other = mirrored_name(name);
  // The first letter that changed is the side's: L/R or Left/Right.
  for (std::size_t i = 0; i < name.size(); ++i)
    if (name[i] != other[i]) return std::tolower(static_cast<unsigned char>(name[i])) == 'l' ? Side::Left : Side::Right;
  return Side::None;
}

int mirrored_bone(const Skeleton& skeleton, int bone) {
  const std::string other = mirrored_name(skeleton[bone].name);
  const int found = other == skeleton[bone].name ? -1 : bone_named(skeleton, other);
  return found >= 0 ? found : bone;
}

}  // namespace kinema
