#pragma once
// The interface of the module libkinema_assimp.so (engine/kinema/modules/
// assimp_import.cpp), which load_assimp's child process loads: Assimp and the
// conversion of its scene to glTF live there, so that only that child loads
// Assimp.
//
//   kinema_assimp_import(path) reads the file and returns the child's answer:
//   'G', the JSON {"read": [notes], "unkept": [parts]}, a newline and the GLB;
//   or 'E', the place, a newline and the problem.
#include <string>

namespace kinema {

using AssimpImport = std::string (*)(const std::string& path);

}  // namespace kinema
