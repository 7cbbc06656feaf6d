#include "kinema/document/morph_names.h"

namespace kinema {

namespace {

template <typename Item>
int index_named(const std::vector<Item>& items, const std::string& text) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == text) return static_cast<int>(i);
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos) return -1;
  const int index = std::stoi(text);
  return index < static_cast<int>(items.size()) ? index : -1;
}

}  // namespace

int morph_set_index(const std::vector<MorphSet>& sets, const std::string& text) { return index_named(sets, text); }

int morph_target_index(const MorphSet& set, const std::string& text) { return index_named(set.targets, text); }

}  // namespace kinema
