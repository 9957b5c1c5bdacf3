#pragma once
// PLY as a faithful in-memory document: every element and property of the file, values kept
// as double (exact for every PLY scalar type), so read → write reproduces the file's values
// bit for bit. Mapping to points/normals/colours/faces lives in cloud.hpp.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tec::ply {

enum class Type : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };
enum class Format { ascii, binary_little_endian, binary_big_endian };

std::size_t type_size(Type t);
const char* type_name(Type t);  // the classic names: char uchar short ushort int uint float double
std::optional<Type> parse_type(std::string_view name);  // classic and sized names (int8 … float64)
const char* format_name(Format f);
bool is_integer(Type t);

struct Property {
  std::string name;
  Type type = Type::float32;
  bool is_list = false;
  Type count_type = Type::uint8;    // lists only: type of the per-element length
  std::vector<double> values;       // scalars: one per element; lists: all items, concatenated
  std::vector<std::size_t> offsets;  // lists only: element i's items are [offsets[i], offsets[i+1])

  std::size_t list_size(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;

  const Property* find(std::string_view prop) const;
  Property* find(std::string_view prop);
};

struct File {
  Format format = Format::binary_little_endian;
  std::vector<std::string> comments;
  std::vector<std::string> obj_info;
  std::vector<Element> elements;

  const Element* find(std::string_view element) const;
  Element* find(std::string_view element);
};

// Parses a whole PLY document. `name` is the file named in errors (Exit::data).
File parse(std::string_view bytes, const std::string& name);
// Reads `path` ("-" = stdin) and parses it.
File read(const std::string& path);
// Serializes in doc.format. Values must fit their declared types (checked: Exit::internal).
std::string serialize(const File& doc);

}  // namespace tec::ply
