#include "kinema/offline/read_ply.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

#include "kinema/offline/file_io.h"
#include "kinema/runtime/error.h"

namespace kinema {

namespace {

// Counts above this are refused outright: no real mesh has a billion vertices,
// and it keeps every index inside an int.
constexpr std::uint64_t kMaxCount = 1000000000;

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };
enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct Property {
  std::string name;
  bool is_list = false;
  Type count_type = Type::UInt8;  // lists only
  Type value_type = Type::Float32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  int header_line = 0;
  std::vector<Property> properties;
};

bool parse_type(const std::string& name, Type& type) {
  static const struct {
    const char* name;
    Type type;
  } kTypes[] = {{"char", Type::Int8},     {"int8", Type::Int8},       {"uchar", Type::UInt8},
                {"uint8", Type::UInt8},   {"short", Type::Int16},     {"int16", Type::Int16},
                {"ushort", Type::UInt16}, {"uint16", Type::UInt16},   {"int", Type::Int32},
                {"int32", Type::Int32},   {"uint", Type::UInt32},     {"uint32", Type::UInt32},
                {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64},
                {"float64", Type::Float64}};
  for (const auto& candidate : kTypes) {
    if (name == candidate.name) {
      type = candidate.type;
      return true;
    }
  }
  return false;
}

std::size_t type_size(Type type) {
  switch (type) {
    case Type::Int8:
    case Type::UInt8: return 1;
    case Type::Int16:
    case Type::UInt16: return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32: return 4;
    case Type::Float64: break;
  }
  return 8;
}

bool is_integer(Type type) { return type != Type::Float32 && type != Type::Float64; }

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// A header is a few hundred bytes. One that has not ended within its first
// MiB is refused, and read_ply checks that before reading the whole file
// (up to kMaxInputBytes), so a file of one endless header line fails fast.
constexpr std::size_t kMaxHeaderBytes = std::size_t(1) << 20;

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t data_offset = 0;  // first byte after "end_header\n"
};

Header parse_header(const std::string& path, const std::string& bytes) {
  Header header;
  bool has_format = false;
  std::size_t offset = 0;
  for (int line_number = 1;; ++line_number) {
    const std::string place = "header line " + std::to_string(line_number);
    const std::size_t end = bytes.find('\n', offset);
    if (end != std::string::npos ? end >= kMaxHeaderBytes : bytes.size() > kMaxHeaderBytes)
      throw Error(path, place, "the header runs past its first " + std::to_string(kMaxHeaderBytes >> 20) +
                                   " MiB without an end_header line");
    if (end == std::string::npos)
      throw Error(path, place, "the header ends without an end_header line (file truncated?)");
    std::string line = bytes.substr(offset, end - offset);
    offset = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line != "ply") throw Error(path, place, "not a PLY file (the first line is not \"ply\")");
      continue;
    }
    const std::vector<std::string> words = split_words(line);
    if (words.empty()) continue;
    const std::string& keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") {
      if (!has_format) throw Error(path, place, "end_header before any format line");
      header.data_offset = offset;
      return header;
    }
    if (keyword == "format") {
      if (words.size() != 3) throw Error(path, place, "expected \"format <type> <version>\"");
      if (words[1] == "ascii")
        header.format = Format::Ascii;
      else if (words[1] == "binary_little_endian")
        header.format = Format::BinaryLittleEndian;
      else if (words[1] == "binary_big_endian")
        header.format = Format::BinaryBigEndian;
      else
        throw Error(path, place,
                    "unknown format \"" + words[1] +
                        "\" (expected ascii, binary_little_endian or binary_big_endian)");
      has_format = true;
      continue;
    }
    if (!has_format) throw Error(path, place, "expected the format line before \"" + keyword + "\"");
    if (keyword == "element") {
      if (words.size() != 3) throw Error(path, place, "expected \"element <name> <count>\"");
      Element element;
      element.name = words[1];
      element.header_line = line_number;
      const std::string& count = words[2];
      const auto [rest, ec] = std::from_chars(count.data(), count.data() + count.size(), element.count);
      if (ec == std::errc::result_out_of_range || (ec == std::errc() && element.count > kMaxCount))
        throw Error(path, place, "element count " + count + " is more than the limit of 1e9");
      if (ec != std::errc() || rest != count.data() + count.size())
        throw Error(path, place, "element count \"" + count + "\" is not a non-negative integer");
      for (const Element& other : header.elements)
        if (other.name == element.name)
          throw Error(path, place, "a second \"" + element.name + "\" element");
      header.elements.push_back(element);
      continue;
    }
    if (keyword == "property") {
      if (header.elements.empty()) throw Error(path, place, "property before any element");
      Property property;
      if (words.size() == 5 && words[1] == "list") {
        property.is_list = true;
        if (!parse_type(words[2], property.count_type))
          throw Error(path, place, "unknown type \"" + words[2] + "\"");
        if (!is_integer(property.count_type))
          throw Error(path, place, "a list's count type must be an integer type, not " + words[2]);
        if (!parse_type(words[3], property.value_type))
          throw Error(path, place, "unknown type \"" + words[3] + "\"");
        property.name = words[4];
      } else if (words.size() == 3 && words[1] != "list") {
        if (!parse_type(words[1], property.value_type))
          throw Error(path, place, "unknown type \"" + words[1] + "\"");
        property.name = words[2];
      } else {
        throw Error(path, place,
                    "expected \"property <type> <name>\" or \"property list <count type> <type> <name>\"");
      }
      header.elements.back().properties.push_back(property);
      continue;
    }
    throw Error(path, place, "unknown header keyword \"" + keyword + "\"");
  }
}

// Where in the data a value is read: "vertex 12", "face 3". Made into text
// only for an error, since it changes with every row.
struct Place {
  const std::string* element;
  std::uint64_t row;
  std::string text() const { return *element + " " + std::to_string(row); }
};

// Reads values one by one from the data section, in either encoding, never
// past its end; a read past the end throws with the place being read.
class DataReader {
 public:
  DataReader(const std::string& path, const std::string& bytes, std::size_t offset, Format format)
      : path_(path), bytes_(bytes), offset_(offset), format_(format) {
    const std::uint16_t probe = 1;
    unsigned char first;
    std::memcpy(&first, &probe, 1);
    swap_ = (format == Format::BinaryBigEndian) == (first == 1);
  }

  std::size_t bytes_left() const { return bytes_.size() - offset_; }

  // A list's length, or a vertex index: any integer type.
  std::int64_t integer(Type type, const Place& place) {
    if (format_ == Format::Ascii) return token_value<std::int64_t>(place, "is not an integer");
    if (type == Type::Float32 || type == Type::Float64)
      throw Error(path_, place.text(), "a floating-point value where an integer is needed");
    return binary_value<std::int64_t>(type, place);
  }

  double real(Type type, const Place& place) {
    if (format_ == Format::Ascii) return token_value<double>(place, "is not a number");
    return binary_value<double>(type, place);
  }

  // The next ASCII token read whole as a T.
  template <typename T>
  T token_value(const Place& place, const char* problem) {
    const std::string_view token = next_token(place);
    T value{};
    const auto [rest, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (ec != std::errc() || rest != token.data() + token.size())
      throw Error(path_, place.text(), "\"" + std::string(token) + "\" " + problem);
    return value;
  }

  // The next binary value, stored as `type`, converted to T.
  template <typename T>
  T binary_value(Type type, const Place& place) {
    switch (type) {
      case Type::Int8: return static_cast<T>(load<std::int8_t>(place));
      case Type::UInt8: return static_cast<T>(load<std::uint8_t>(place));
      case Type::Int16: return static_cast<T>(load<std::int16_t>(place));
      case Type::UInt16: return static_cast<T>(load<std::uint16_t>(place));
      case Type::Int32: return static_cast<T>(load<std::int32_t>(place));
      case Type::UInt32: return static_cast<T>(load<std::uint32_t>(place));
      case Type::Float32: return static_cast<T>(load<float>(place));
      case Type::Float64: break;
    }
    return static_cast<T>(load<double>(place));
  }

  // Reads a list's length and checks that the bytes left can hold that many values.
  std::int64_t list_length(const Property& property, const Place& place) {
    const std::int64_t n = integer(property.count_type, place);
    if (n < 0) throw Error(path_, place.text(), "negative list length " + std::to_string(n));
    const std::size_t room = format_ == Format::Ascii ? (bytes_left() + 1) / 2
                                                      : bytes_left() / type_size(property.value_type);
    if (static_cast<std::uint64_t>(n) > room)
      throw Error(path_, place.text(),
                  "list of " + std::to_string(n) + " values runs past the end of the file (truncated?)");
    return n;
  }

  void skip(const Property& property, const Place& place) {
    if (!property.is_list) {
      real(property.value_type, place);
      return;
    }
    const std::int64_t n = list_length(property, place);
    for (std::int64_t k = 0; k < n; ++k) real(property.value_type, place);
  }

 private:
  template <class T>
  T load(const Place& place) {
    if (bytes_left() < sizeof(T)) throw Error(path_, place.text(), "the data ends here (file truncated?)");
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    if (swap_)
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

  std::string_view next_token(const Place& place) {
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (offset_ < bytes_.size() && is_space(bytes_[offset_])) ++offset_;
    if (offset_ == bytes_.size()) throw Error(path_, place.text(), "the data ends here (file truncated?)");
    const std::size_t start = offset_;
    while (offset_ < bytes_.size() && !is_space(bytes_[offset_])) ++offset_;
    return std::string_view(bytes_).substr(start, offset_ - start);
  }

  const std::string& path_;
  const std::string& bytes_;
  std::size_t offset_;
  Format format_;
  bool swap_ = false;
};

// Fewest bytes one row of the element can take: every ascii value needs a
// character and a separator; a binary list at least its count.
std::size_t min_row_bytes(const Element& element, Format format) {
  std::size_t bytes = 0;
  for (const Property& property : element.properties) {
    if (format == Format::Ascii)
      bytes += 2;
    else
      bytes += type_size(property.is_list ? property.count_type : property.value_type);
  }
  return bytes;
}

int find_property(const Element& element, const std::string& name) {
  for (std::size_t p = 0; p < element.properties.size(); ++p)
    if (element.properties[p].name == name) return static_cast<int>(p);
  return -1;
}

}  // namespace

void read_ply(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (in && std::filesystem::is_regular_file(path, ec)) {  // read_file names any other failure
    std::string head(kMaxHeaderBytes + 1, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    parse_header(path, head);
  }
  parse_ply(path, read_file(path), V, F);
}

void parse_ply(const std::string& path, const std::string& bytes, Eigen::MatrixXd& V,
               Eigen::MatrixXi& F) {
  const Header header = parse_header(path, bytes);

  const Element* vertex = nullptr;
  const Element* face = nullptr;
  int xyz[3] = {-1, -1, -1};
  int indices = -1;
  for (const Element& element : header.elements) {
    const std::string place = "header line " + std::to_string(element.header_line);
    if (element.name == "vertex") {
      vertex = &element;
      const char* names[3] = {"x", "y", "z"};
      for (int c = 0; c < 3; ++c) {
        xyz[c] = find_property(element, names[c]);
        if (xyz[c] < 0) throw Error(path, place, std::string("the vertex element has no property ") + names[c]);
        if (element.properties[xyz[c]].is_list)
          throw Error(path, place, std::string("vertex property ") + names[c] + " is a list");
      }
    } else if (element.name == "face") {
      face = &element;
      indices = find_property(element, "vertex_indices");
      if (indices < 0) indices = find_property(element, "vertex_index");
      if (indices < 0)
        throw Error(path, place, "the face element has no vertex_indices (or vertex_index) list");
      const Property& list = element.properties[indices];
      if (!list.is_list) throw Error(path, place, "the face property " + list.name + " is not a list");
      if (!is_integer(list.value_type))
        throw Error(path, place, "face indices must have an integer type");
    }
  }
  if (!vertex) throw Error(path, "header", "no vertex element");

  // Refuse counts the file cannot hold before allocating anything for them.
  std::size_t left = bytes.size() - header.data_offset + (header.format == Format::Ascii ? 1 : 0);
  for (const Element& element : header.elements) {
    const std::size_t row = min_row_bytes(element, header.format);
    if (row > 0 && element.count > left / row)
      throw Error(path, "header line " + std::to_string(element.header_line),
                  "element " + element.name + " claims " + std::to_string(element.count) +
                      " rows, more than the " + std::to_string(bytes.size() - header.data_offset) +
                      " bytes of data can hold");
    left -= element.count * row;
  }

  const Eigen::Index vertex_count = static_cast<Eigen::Index>(vertex->count);
  V.resize(vertex_count, 3);
  std::vector<int> triangles;
  std::vector<std::int64_t> polygon;
  DataReader reader(path, bytes, header.data_offset, header.format);
  for (const Element& element : header.elements) {
    for (std::uint64_t row = 0; row < element.count; ++row) {
      const Place place{&element.name, row};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const Property& property = element.properties[p];
        const int index = static_cast<int>(p);
        if (&element == vertex && (index == xyz[0] || index == xyz[1] || index == xyz[2])) {
          const double value = reader.real(property.value_type, place);
          if (!std::isfinite(value)) throw Error(path, place.text(), property.name + " is not a finite number");
          V(static_cast<Eigen::Index>(row), index == xyz[0] ? 0 : index == xyz[1] ? 1 : 2) = value;
        } else if (&element == face && index == indices) {
          const std::int64_t n = reader.list_length(property, place);
          if (n < 3)
            throw Error(path, place.text(), "has " + std::to_string(n) + " vertices; a face needs at least 3");
          polygon.resize(static_cast<std::size_t>(n));
          for (std::int64_t& v : polygon) {
            v = reader.integer(property.value_type, place);
            if (v < 0 || v >= vertex_count)
              throw Error(path, place.text(),
                          "vertex index " + std::to_string(v) + " out of range [0, " +
                              std::to_string(vertex_count) + ")");
          }
          for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
            triangles.push_back(static_cast<int>(polygon[0]));
            triangles.push_back(static_cast<int>(polygon[k]));
            triangles.push_back(static_cast<int>(polygon[k + 1]));
          }
        } else {
          reader.skip(property, place);
        }
      }
    }
  }
  F = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(
      triangles.data(), static_cast<Eigen::Index>(triangles.size() / 3), 3);
}

}  // namespace kinema
