#include "kinema/retargeting/bone_map.h"

#include <algorithm>
#include <cctype>
#include <map>

#include "kinema/runtime/parents_first_order.h"

namespace kinema {
namespace {

// Words of a name: split at separators, at a lower-to-upper change
// ("upArm") and before the last capital of a run that a lower-case letter
// follows ("LHip" is L, Hip); digits stay with the word before them.
std::vector<std::string> words_of(const std::string& name) {
  std::vector<std::string> words;
  std::string word;
  const auto flush = [&] {
    if (!word.empty()) words.push_back(word);
    word.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c == '.' || c == '_' || c == '-' || c == ' ') {
      flush();
      continue;
    }
    if (std::isupper(c) && !word.empty()) {
      const unsigned char before = static_cast<unsigned char>(word.back());
      const bool next_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if (std::islower(before) || std::isdigit(before) || (std::isupper(before) && next_lower)) flush();
    }
    word.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return words;
}

const std::map<std::string, std::string>& synonyms() {
  static const std::map<std::string, std::string> table = {
      {"hips", "hips"},         {"hip", "hips"},          {"pelvis", "hips"},     {"spine", "spine"},
      {"neck", "neck"},         {"head", "head"},         {"shoulder", "shoulder"}, {"clavicle", "shoulder"},
      {"collar", "shoulder"},   {"upperarm", "upperarm"}, {"arm", "upperarm"},    {"humerus", "upperarm"},
      {"uparm", "upperarm"},    {"forearm", "forearm"},   {"lowerarm", "forearm"}, {"elbow", "forearm"},
      {"radius", "forearm"},    {"hand", "hand"},         {"wrist", "hand"},      {"thigh", "thigh"},
      {"upleg", "thigh"},       {"upperleg", "thigh"},    {"femur", "thigh"},     {"shin", "shin"},
      {"leg", "shin"},          {"lowerleg", "shin"},     {"calf", "shin"},       {"knee", "shin"},
      {"tibia", "shin"},        {"foot", "foot"},         {"ankle", "foot"},      {"toe", "toe"},
      {"toes", "toe"},          {"toebase", "toe"},       {"ball", "toe"},
  };
  return table;
}

std::string canonical_part(const std::string& joined) {
  const auto it = synonyms().find(joined);
  return it == synonyms().end() ? joined : it->second;
}

// The name with its namespace or path dropped.
std::string base_name(const std::string& name) {
  const std::size_t cut = name.find_last_of(":|");
  return cut == std::string::npos ? name : name.substr(cut + 1);
}

// Case and separators aside: what two names must share to be "the same name".
std::string plain_name(const std::string& name) {
  std::string out;
  for (const unsigned char c : base_name(name))
    if (std::isalnum(c)) out.push_back(static_cast<char>(std::tolower(c)));
  return out;
}

}  // namespace

BoneNameParts read_bone_name(const std::string& name) {
  std::vector<std::string> words = words_of(base_name(name));
  if (!words.empty() && words.front().rfind("bip", 0) == 0 && words.size() > 1) words.erase(words.begin());
  BoneNameParts parts;
  std::string joined;
  for (const std::string& word : words) {
    if (!parts.side && (word == "l" || word == "left")) parts.side = 'L';
    else if (!parts.side && (word == "r" || word == "right")) parts.side = 'R';
    else joined += word;
  }
  // CMU's ASF names run side and part together: "lhumerus", "rfemur".
  if (!parts.side && joined.size() > 1 && (joined[0] == 'l' || joined[0] == 'r') && !synonyms().count(joined) &&
      synonyms().count(joined.substr(1))) {
    parts.side = joined[0] == 'l' ? 'L' : 'R';
    joined.erase(0, 1);
  }
  parts.part = canonical_part(joined);
  return parts;
}

std::vector<int> find_bone_map(const Skeleton& target, const Skeleton& source) {
  std::vector<int> map(target.size(), -1);
  std::vector<char> used(source.size(), 0);
  const std::vector<int> order = parents_first_order(target);
  // Same names first, so that a part two bones share ("Spine", "Spine1") goes
  // to the bone of that very name.
  for (const int t : order) {
    const std::string name = plain_name(target[t].name);
    for (std::size_t s = 0; s < source.size(); ++s)
      if (!used[s] && plain_name(source[s].name) == name) {
        map[t] = static_cast<int>(s);
        used[s] = 1;
        break;
      }
  }
  for (const int t : order) {
    if (map[t] >= 0) continue;
    const BoneNameParts want = read_bone_name(target[t].name);
    if (want.part.empty()) continue;
    for (const int s : parents_first_order(source)) {
      if (used[s]) continue;
      const BoneNameParts have = read_bone_name(source[s].name);
      if (have.side == want.side && have.part == want.part) {
        map[t] = s;
        used[s] = 1;
        break;
      }
    }
  }
  return map;
}

double leg_length(const Skeleton& skeleton) {
  for (const char side : {'L', 'R', '\0'}) {
    double thigh = -1, shin = -1;
    for (const Bone& bone : skeleton) {
      const BoneNameParts parts = read_bone_name(bone.name);
      if (parts.side != side) continue;
      if (parts.part == "thigh" && thigh < 0) thigh = bone.length;
      if (parts.part == "shin" && shin < 0) shin = bone.length;
    }
    if (thigh >= 0 && shin >= 0) return thigh + shin;
  }
  return 0.0;
}

}  // namespace kinema
