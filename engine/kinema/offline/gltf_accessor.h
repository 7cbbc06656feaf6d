#pragma once
// Reads one glTF accessor's elements as doubles, after checking that every
// byte it touches lies inside its buffer view and buffer: no read out of
// bounds, and nothing allocated before the count is checked against the bytes
// that hold it. Sparse accessors are applied over their base values.
//
// Inputs:
//   file        the glTF file's path, for errors
//   gltf        the document as tinygltf parsed it (buffers loaded)
//   index       accessor index
//   use         what the accessor is read as, for errors ("meshes[0].primitives[1].POSITION")
//   types       allowed element types (TINYGLTF_TYPE_*); MAT4 is the only matrix type
//   components  allowed component types (TINYGLTF_COMPONENT_TYPE_*)
//   numbers     Integers: components read as they are, normalized forbidden;
//               Reals: FLOAT, or integers that must be normalized (mapped to [0,1] or [-1,1]);
//               Quantized: FLOAT, or integers normalized or read as they are
//               (KHR_mesh_quantization's positions and texture coordinates)
// Outputs:
//   returns     width (numbers per element), count (elements, ≥ 1) and
//               values (count·width numbers, element by element, all finite)
// Throws kinema::Error(file, "accessors[i]", problem) for every rule broken.
#include <cstddef>
#include <initializer_list>
#include <string>
#include <tiny_gltf.h>
#include <vector>

namespace kinema {

struct AccessorValues {
  int width = 0;
  std::size_t count = 0;
  std::vector<double> values;

  const double* operator[](std::size_t element) const { return values.data() + element * width; }
};

enum class AccessorNumbers { Integers, Reals, Quantized };

// Bytes of one component of a glTF component type (TINYGLTF_COMPONENT_TYPE_*,
// the numbers glTF's JSON uses), 0 for a number that names none.
int gltf_component_size(int component);

AccessorValues read_accessor(const std::string& file, const tinygltf::Model& gltf, int index,
                             const std::string& use, std::initializer_list<int> types,
                             std::initializer_list<int> components, AccessorNumbers numbers);

}  // namespace kinema
