#pragma once
// The "not used" lines of kinema info: the parts of a file Kinema reads
// past, one line per kind with where they are, for the glTF reader
// (gltf_unkept.h) and the Assimp import (load_assimp.h) alike.
//
// add(kind, place) records one part; lines() gives, per kind in the order
// first found, "kind (place)", or "N × kind (first, second and N-2 more)".
#include <map>
#include <string>
#include <vector>

namespace kinema {

struct UnkeptParts {
  std::map<std::string, std::vector<std::string>> places;  // kind -> places, in file order
  std::vector<std::string> order;                          // kinds in the order first found

  void add(const std::string& kind, const std::string& place) {
    if (!places.count(kind)) order.push_back(kind);
    places[kind].push_back(place);
  }

  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    for (const std::string& kind : order) {
      const std::vector<std::string>& at = places.at(kind);
      std::string line = (at.size() > 1 ? std::to_string(at.size()) + " × " : "") + kind + " (" + at.front();
      if (at.size() > 1) line += at.size() == 2 ? ", " + at[1] : ", " + at[1] + " and " + std::to_string(at.size() - 2) + " more";
      out.push_back(line + ")");
    }
    return out;
  }
};

}  // namespace kinema
