#include "kinema/offline/gltf_accessor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "kinema/runtime/error.h"

namespace kinema {

namespace {

int type_width(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;  // MAT2 and MAT3 have column padding; Kinema reads neither
  }
}

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    default: return "type " + std::to_string(type);
  }
}

std::string component_name(int component) {
  switch (component) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    default: return "component type " + std::to_string(component);
  }
}

template <typename Names>
std::string alternatives(std::initializer_list<int> list, Names names) {
  std::string s;
  for (const int x : list) s += (s.empty() ? "" : " or ") + names(x);
  return s;
}

// glTF is little-endian, as is every machine Kinema builds for (x86-64, arm64).
template <typename Scalar>
Scalar load(const unsigned char* p) {
  Scalar v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// One component, per the glTF 2.0 specification's "Animation / Accessor data
// normalization" rules for normalized integers.
double decode(const unsigned char* p, int component, bool normalized) {
  switch (component) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const double v = load<std::int8_t>(p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const double v = load<std::uint8_t>(p);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const double v = load<std::int16_t>(p);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const double v = load<std::uint16_t>(p);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return load<std::uint32_t>(p);
    default: return load<float>(p);
  }
}

struct ViewBytes {
  const unsigned char* data;
  std::size_t size;
  std::size_t stride;  // 0 when the view has none
};

ViewBytes view_bytes(const std::string& file, const tinygltf::Model& gltf, int index,
                     const std::string& use) {
  const std::string place = "bufferViews[" + std::to_string(index) + "]";
  if (index < 0 || index >= static_cast<int>(gltf.bufferViews.size()))
    throw Error(file, use, "buffer view " + std::to_string(index) + " does not exist");
  const tinygltf::BufferView& view = gltf.bufferViews[index];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(gltf.buffers.size()))
    throw Error(file, place, "buffer " + std::to_string(view.buffer) + " does not exist");
  const std::vector<unsigned char>& buffer = gltf.buffers[view.buffer].data;
  if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
    throw Error(file, place, "bytes " + std::to_string(view.byteOffset) + " + " +
                                 std::to_string(view.byteLength) + " run past the end of buffer " +
                                 std::to_string(view.buffer) + " (" + std::to_string(buffer.size()) + " bytes)");
  if (view.byteStride != 0 && (view.byteStride < 4 || view.byteStride > 252 || view.byteStride % 4 != 0))
    throw Error(file, place, "byteStride " + std::to_string(view.byteStride) + " is not a multiple of 4 in [4, 252]");
  return {buffer.data() + view.byteOffset, view.byteLength, view.byteStride};
}

// Checks that count elements of element_size bytes, stride apart, starting at
// offset, fit in size bytes.
bool fits(std::size_t size, std::size_t offset, std::size_t count, std::size_t stride,
          std::size_t element_size) {
  if (offset > size || element_size > size - offset) return false;
  return count - 1 <= (size - offset - element_size) / stride;
}

}  // namespace

int gltf_component_size(int component) {
  switch (component) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

AccessorValues read_accessor(const std::string& file, const tinygltf::Model& gltf, int index,
                             const std::string& use, std::initializer_list<int> types,
                             std::initializer_list<int> components, AccessorNumbers numbers) {
  if (index < 0 || index >= static_cast<int>(gltf.accessors.size()))
    throw Error(file, use, "accessor " + std::to_string(index) + " does not exist");
  const tinygltf::Accessor& accessor = gltf.accessors[index];
  const std::string place = "accessors[" + std::to_string(index) + "]";
  auto fail = [&](const std::string& problem) { throw Error(file, place, problem + " (read as " + use + ")"); };

  if (std::find(types.begin(), types.end(), accessor.type) == types.end())
    fail("type is " + type_name(accessor.type) + ", expected " + alternatives(types, type_name));
  const int component = accessor.componentType;
  if (std::find(components.begin(), components.end(), component) == components.end())
    fail("componentType is " + component_name(component) + ", expected " + alternatives(components, component_name));
  const bool is_float = component == TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (accessor.normalized && (is_float || numbers == AccessorNumbers::Integers))
    fail(component_name(component) + " components here cannot be normalized");
  if (!accessor.normalized && !is_float && numbers == AccessorNumbers::Reals)
    fail(component_name(component) + " components here must be normalized");
  if (accessor.count == 0) fail("count is 0");

  AccessorValues out;
  out.width = type_width(accessor.type);
  out.count = accessor.count;
  const std::size_t size = static_cast<std::size_t>(gltf_component_size(component));
  const std::size_t element_size = size * out.width;

  if (accessor.bufferView >= 0) {
    const ViewBytes view = view_bytes(file, gltf, accessor.bufferView, place);
    const std::size_t stride = view.stride ? view.stride : element_size;
    if (stride < element_size) fail("byteStride " + std::to_string(stride) + " is less than an element");
    if (!fits(view.size, accessor.byteOffset, accessor.count, stride, element_size))
      fail("byteOffset " + std::to_string(accessor.byteOffset) + " and count " + std::to_string(accessor.count) +
           " run past the end of buffer view " + std::to_string(accessor.bufferView) + " (" +
           std::to_string(view.size) + " bytes)");
    out.values.resize(out.count * out.width);
    for (std::size_t e = 0; e < out.count; ++e) {
      const unsigned char* p = view.data + accessor.byteOffset + e * stride;
      for (int c = 0; c < out.width; ++c) out.values[e * out.width + c] = decode(p + c * size, component, accessor.normalized);
    }
  } else {
    // All zeros, unless sparse values replace some. The elements must be no
    // more than the file's buffers could hold, so that a tiny file cannot ask
    // for a huge allocation.
    std::size_t bytes = 0;
    for (const tinygltf::Buffer& buffer : gltf.buffers) bytes += buffer.data.size();
    if (accessor.count > bytes / element_size)
      fail("count " + std::to_string(accessor.count) + " with no buffer view is more than the file's " +
           std::to_string(bytes) + " buffer bytes could hold");
    out.values.assign(out.count * out.width, 0.0);
  }

  if (accessor.sparse.isSparse) {
    const auto& sparse = accessor.sparse;
    if (sparse.count < 1 || static_cast<std::size_t>(sparse.count) > accessor.count)
      fail("sparse count " + std::to_string(sparse.count) + " is not in [1, count]");
    const int index_type = sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail("sparse indices have " + component_name(index_type) + " components, expected an unsigned integer type");
    const std::size_t n = static_cast<std::size_t>(sparse.count);
    const std::size_t index_size = static_cast<std::size_t>(gltf_component_size(index_type));
    const ViewBytes indices = view_bytes(file, gltf, sparse.indices.bufferView, place + ".sparse.indices");
    const ViewBytes values = view_bytes(file, gltf, sparse.values.bufferView, place + ".sparse.values");
    if (sparse.indices.byteOffset < 0 || !fits(indices.size, sparse.indices.byteOffset, n, index_size, index_size))
      fail("sparse indices run past the end of their buffer view");
    if (sparse.values.byteOffset < 0 || !fits(values.size, sparse.values.byteOffset, n, element_size, element_size))
      fail("sparse values run past the end of their buffer view");
    double previous = -1.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double target = decode(indices.data + sparse.indices.byteOffset + k * index_size, index_type, false);
      if (!(target > previous) || target >= static_cast<double>(accessor.count))
        fail("sparse index " + std::to_string(k) + " is out of range or not increasing");
      previous = target;
      const unsigned char* p = values.data + sparse.values.byteOffset + k * element_size;
      const std::size_t e = static_cast<std::size_t>(target);
      for (int c = 0; c < out.width; ++c) out.values[e * out.width + c] = decode(p + c * size, component, accessor.normalized);
    }
  }

  if (is_float)
    for (std::size_t i = 0; i < out.values.size(); ++i)
      if (!std::isfinite(out.values[i])) fail("element " + std::to_string(i / out.width) + " is not finite");
  return out;
}

}  // namespace kinema
