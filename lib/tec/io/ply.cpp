#include "tec/io/ply.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"

namespace tec::ply {
namespace {

struct TypeInfo {
  const char* classic;
  const char* sized;
  std::size_t size;
  double lo, hi;  // representable range for integer types
};

constexpr std::array<TypeInfo, 8> kTypes = {{
    {"char", "int8", 1, -128.0, 127.0},
    {"uchar", "uint8", 1, 0.0, 255.0},
    {"short", "int16", 2, -32768.0, 32767.0},
    {"ushort", "uint16", 2, 0.0, 65535.0},
    {"int", "int32", 4, -2147483648.0, 2147483647.0},
    {"uint", "uint32", 4, 0.0, 4294967295.0},
    {"float", "float32", 4, 0, 0},
    {"double", "float64", 8, 0, 0},
}};

const TypeInfo& info(Type t) { return kTypes[static_cast<std::size_t>(t)]; }

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

template <typename T>
T load(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

double load_value(Type t, const unsigned char* p, bool swap) {
  switch (t) {
    case Type::int8: return load<std::int8_t>(p, swap);
    case Type::uint8: return load<std::uint8_t>(p, swap);
    case Type::int16: return load<std::int16_t>(p, swap);
    case Type::uint16: return load<std::uint16_t>(p, swap);
    case Type::int32: return load<std::int32_t>(p, swap);
    case Type::uint32: return load<std::uint32_t>(p, swap);
    case Type::float32: return load<float>(p, swap);
    case Type::float64: return load<double>(p, swap);
  }
  return 0;
}

template <typename T>
void store(std::string& out, T v, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// The message is built only on failure: this runs once per value written.
void check_fits(Type t, double v, const Element& e, const Property& p, const char* what = "value") {
  if (t == Type::float32 || t == Type::float64) return;
  const TypeInfo& ti = info(t);
  if (!(v >= ti.lo && v <= ti.hi) || v != std::floor(v))
    fail(Exit::internal, "", std::string("PLY writer: ") + what + " " + format_double(v) + " of '" + e.name + "." +
                                 p.name + "' does not fit type " + ti.classic);
}

void store_value(std::string& out, Type t, double v, bool swap) {
  switch (t) {
    case Type::int8: store(out, static_cast<std::int8_t>(v), swap); break;
    case Type::uint8: store(out, static_cast<std::uint8_t>(v), swap); break;
    case Type::int16: store(out, static_cast<std::int16_t>(v), swap); break;
    case Type::uint16: store(out, static_cast<std::uint16_t>(v), swap); break;
    case Type::int32: store(out, static_cast<std::int32_t>(v), swap); break;
    case Type::uint32: store(out, static_cast<std::uint32_t>(v), swap); break;
    case Type::float32: store(out, static_cast<float>(v), swap); break;
    case Type::float64: store(out, v, swap); break;
  }
}

void append_ascii(std::string& out, Type t, double v) {
  char buf[64];
  std::to_chars_result r{};
  if (t == Type::float32) {
    r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v));
  } else if (t == Type::float64) {
    r = std::to_chars(buf, buf + sizeof buf, v);
  } else {
    r = std::to_chars(buf, buf + sizeof buf, static_cast<long long>(v));
  }
  out.append(buf, r.ptr);
}

// Header parsing -----------------------------------------------------------------------------

struct Header {
  File doc;
  std::size_t data_offset = 0;
};

Header parse_header(std::string_view bytes, const std::string& name) {
  if (bytes.empty()) fail(Exit::data, name, "empty file");
  if (bytes.size() < 4 || bytes.substr(0, 3) != "ply" || (bytes[3] != '\n' && bytes[3] != '\r'))
    fail(Exit::data, name, "not a PLY file (no 'ply' magic line)");
  Header h;
  bool have_format = false;
  std::size_t pos = 0;
  int line_no = 0;
  for (;;) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) fail(Exit::data, name, "PLY header has no end_header line");
    std::string_view line = bytes.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = eol + 1;
    ++line_no;
    const std::string at = "PLY header line " + std::to_string(line_no) + ": ";
    if (line_no == 1) continue;  // "ply"
    auto tok = split_tokens(line, " \t");
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "end_header") break;
    if (kw == "comment" || kw == "obj_info") {
      std::string_view rest = line.substr(kw.size());
      if (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
      (kw == "comment" ? h.doc.comments : h.doc.obj_info).emplace_back(rest);
    } else if (kw == "format") {
      if (tok.size() != 3) fail(Exit::data, name, at + "expected 'format <type> 1.0'");
      if (tok[1] == "ascii") h.doc.format = Format::ascii;
      else if (tok[1] == "binary_little_endian") h.doc.format = Format::binary_little_endian;
      else if (tok[1] == "binary_big_endian") h.doc.format = Format::binary_big_endian;
      else fail(Exit::data, name, at + "unknown format '" + std::string(tok[1]) + "'");
      if (tok[2] != "1.0" && tok[2] != "1") fail(Exit::data, name, at + "unsupported PLY version '" + std::string(tok[2]) + "'");
      have_format = true;
    } else if (kw == "element") {
      if (tok.size() != 3) fail(Exit::data, name, at + "expected 'element <name> <count>'");
      unsigned long long count = 0;
      auto r = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), count);
      if (r.ec != std::errc() || r.ptr != tok[2].data() + tok[2].size())
        fail(Exit::data, name, at + "element count '" + std::string(tok[2]) + "' is not a non-negative integer");
      Element e;
      e.name = std::string(tok[1]);
      e.count = static_cast<std::size_t>(count);
      h.doc.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.doc.elements.empty()) fail(Exit::data, name, at + "property before any element");
      Property p;
      if (tok.size() >= 2 && tok[1] == "list") {
        if (tok.size() != 5) fail(Exit::data, name, at + "expected 'property list <count type> <item type> <name>'");
        auto ct = parse_type(tok[2]);
        auto vt = parse_type(tok[3]);
        if (!ct) fail(Exit::data, name, at + "unknown property type '" + std::string(tok[2]) + "'");
        if (!vt) fail(Exit::data, name, at + "unknown property type '" + std::string(tok[3]) + "'");
        if (!is_integer(*ct)) fail(Exit::data, name, at + "list count type must be an integer type");
        p.is_list = true;
        p.count_type = *ct;
        p.type = *vt;
        p.name = std::string(tok[4]);
      } else {
        if (tok.size() != 3) fail(Exit::data, name, at + "expected 'property <type> <name>'");
        auto t = parse_type(tok[1]);
        if (!t) fail(Exit::data, name, at + "unknown property type '" + std::string(tok[1]) + "'");
        p.type = *t;
        p.name = std::string(tok[2]);
      }
      Element& e = h.doc.elements.back();
      if (e.find(p.name)) fail(Exit::data, name, at + "duplicate property '" + p.name + "' in element '" + e.name + "'");
      e.properties.push_back(std::move(p));
    } else {
      fail(Exit::data, name, at + "unknown keyword '" + std::string(kw) + "'");
    }
  }
  if (!have_format) fail(Exit::data, name, "PLY header has no format line");
  h.data_offset = pos;
  return h;
}

// The least number of bytes one element can occupy; used to refuse counts that the file
// cannot possibly hold before allocating anything for them.
std::size_t min_element_bytes(const Element& e, Format f) {
  std::size_t n = 0;
  for (const Property& p : e.properties) {
    if (f == Format::ascii) n += 2;  // one digit and a separator
    else n += p.is_list ? info(p.count_type).size : info(p.type).size;
  }
  return n;
}

void check_counts(const File& doc, std::size_t available, const std::string& name) {
  std::size_t need = 0;
  for (const Element& e : doc.elements) {
    const std::size_t per = min_element_bytes(e, doc.format);
    if (per == 0) continue;
    if (e.count > available / per || need > available - e.count * per)
      fail(Exit::data, name,
           "truncated or corrupt: header declares " + std::to_string(e.count) + " '" + e.name +
               "' elements, more than the " + std::to_string(available) + " data bytes can hold");
    need += e.count * per;
  }
}

void prepare(File& doc) {
  for (Element& e : doc.elements)
    for (Property& p : e.properties) {
      if (p.is_list) {
        p.offsets.reserve(e.count + 1);
        p.offsets.push_back(0);
      } else {
        p.values.reserve(e.count);
      }
    }
}

void parse_binary(File& doc, std::string_view data, const std::string& name) {
  const bool swap = (doc.format == Format::binary_little_endian) != host_little_endian();
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  const auto* end = p + data.size();
  auto truncated = [&](const Element& e, std::size_t row) {
    fail(Exit::data, name,
         "truncated: data ends in '" + e.name + "' element " + std::to_string(row) + " of " + std::to_string(e.count));
  };
  for (Element& e : doc.elements) {
    if (e.properties.empty()) continue;  // a count of nothing holds no bytes
    for (std::size_t row = 0; row < e.count; ++row) {
      for (Property& prop : e.properties) {
        if (!prop.is_list) {
          const std::size_t sz = info(prop.type).size;
          if (std::size_t(end - p) < sz) truncated(e, row);
          prop.values.push_back(load_value(prop.type, p, swap));
          p += sz;
          continue;
        }
        const std::size_t csz = info(prop.count_type).size;
        if (std::size_t(end - p) < csz) truncated(e, row);
        const double c = load_value(prop.count_type, p, swap);
        p += csz;
        if (c < 0) fail(Exit::data, name, "negative list length in '" + e.name + "' element " + std::to_string(row));
        const std::size_t n = static_cast<std::size_t>(c);
        const std::size_t sz = info(prop.type).size;
        if (std::size_t(end - p) / sz < n) truncated(e, row);
        for (std::size_t k = 0; k < n; ++k, p += sz) prop.values.push_back(load_value(prop.type, p, swap));
        prop.offsets.push_back(prop.values.size());
      }
    }
  }
}

class AsciiCursor {
 public:
  AsciiCursor(std::string_view data, const std::string& name) : s_(data), name_(name) {}

  double next(Type t, const Element& e, std::size_t row, const Property& prop) {
    while (i_ < s_.size() && is_space(s_[i_])) ++i_;
    if (i_ >= s_.size())
      fail(Exit::data, name_,
           "truncated: data ends in '" + e.name + "' element " + std::to_string(row) + " of " + std::to_string(e.count));
    std::size_t j = i_;
    while (j < s_.size() && !is_space(s_[j])) ++j;
    std::string_view tok = s_.substr(i_, j - i_);
    i_ = j;
    auto v = parse_double(tok);
    if (!v)
      fail(Exit::data, name_, "bad number '" + std::string(tok.substr(0, 32)) + "' for property '" + prop.name +
                                  "' of '" + e.name + "' element " + std::to_string(row));
    if (is_integer(t)) {
      const TypeInfo& ti = info(t);
      if (!(*v >= ti.lo && *v <= ti.hi) || *v != std::floor(*v))
        fail(Exit::data, name_, "value '" + std::string(tok.substr(0, 32)) + "' of property '" + prop.name +
                                    "' does not fit type " + ti.classic);
    } else if (t == Type::float32) {
      *v = static_cast<float>(*v);
    }
    return *v;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  std::string_view s_;
  const std::string& name_;
  std::size_t i_ = 0;
};

void parse_ascii(File& doc, std::string_view data, const std::string& name) {
  AsciiCursor cur(data, name);
  for (Element& e : doc.elements)
    for (std::size_t row = 0; row < (e.properties.empty() ? 0 : e.count); ++row)
      for (Property& prop : e.properties) {
        if (!prop.is_list) {
          prop.values.push_back(cur.next(prop.type, e, row, prop));
          continue;
        }
        const double c = cur.next(prop.count_type, e, row, prop);
        if (c < 0) fail(Exit::data, name, "negative list length in '" + e.name + "' element " + std::to_string(row));
        // Each item takes at least two bytes, so a lying length runs into the end of data.
        for (std::size_t k = 0, n = static_cast<std::size_t>(c); k < n; ++k)
          prop.values.push_back(cur.next(prop.type, e, row, prop));
        prop.offsets.push_back(prop.values.size());
      }
}

}  // namespace

std::size_t type_size(Type t) { return info(t).size; }
const char* type_name(Type t) { return info(t).classic; }
bool is_integer(Type t) { return t != Type::float32 && t != Type::float64; }

std::optional<Type> parse_type(std::string_view name) {
  for (std::size_t i = 0; i < kTypes.size(); ++i)
    if (name == kTypes[i].classic || name == kTypes[i].sized) return static_cast<Type>(i);
  return std::nullopt;
}

const char* format_name(Format f) {
  switch (f) {
    case Format::ascii: return "ascii";
    case Format::binary_little_endian: return "binary_little_endian";
    case Format::binary_big_endian: return "binary_big_endian";
  }
  return "?";
}

const Property* Element::find(std::string_view prop) const {
  for (const Property& p : properties)
    if (p.name == prop) return &p;
  return nullptr;
}
Property* Element::find(std::string_view prop) {
  return const_cast<Property*>(static_cast<const Element*>(this)->find(prop));
}
const Element* File::find(std::string_view element) const {
  for (const Element& e : elements)
    if (e.name == element) return &e;
  return nullptr;
}
Element* File::find(std::string_view element) {
  return const_cast<Element*>(static_cast<const File*>(this)->find(element));
}

File parse(std::string_view bytes, const std::string& name) {
  Header h = parse_header(bytes, name);
  const std::string_view data = bytes.substr(h.data_offset);
  check_counts(h.doc, data.size(), name);
  prepare(h.doc);
  if (h.doc.format == Format::ascii) parse_ascii(h.doc, data, name);
  else parse_binary(h.doc, data, name);
  return std::move(h.doc);
}

File read(const std::string& path) { return parse(io::read_all(path), display_input(path)); }

std::string serialize(const File& doc) {
  std::string out = "ply\nformat ";
  out += format_name(doc.format);
  out += " 1.0\n";
  for (const auto& c : doc.comments) out += "comment " + c + "\n";
  for (const auto& c : doc.obj_info) out += "obj_info " + c + "\n";
  for (const Element& e : doc.elements) {
    out += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const Property& p : e.properties) {
      if (p.is_list)
        out += std::string("property list ") + type_name(p.count_type) + " " + type_name(p.type) + " " + p.name + "\n";
      else
        out += std::string("property ") + type_name(p.type) + " " + p.name + "\n";
      const std::size_t expect = p.is_list ? e.count + 1 : e.count;
      if ((p.is_list ? p.offsets.size() : p.values.size()) != expect)
        fail(Exit::internal, "", "PLY writer: property '" + p.name + "' of '" + e.name + "' has the wrong length");
    }
  }
  out += "end_header\n";
  const bool ascii = doc.format == Format::ascii;
  const bool swap = !ascii && ((doc.format == Format::binary_little_endian) != host_little_endian());
  std::size_t estimate = out.size();
  for (const Element& e : doc.elements)
    for (const Property& p : e.properties)
      estimate += p.values.size() * (ascii ? 12 : type_size(p.type)) + (p.is_list ? e.count * 4 : 0);
  out.reserve(estimate);
  for (const Element& e : doc.elements) {
    for (const Property& p : e.properties)
      for (double v : p.values) check_fits(p.type, v, e, p);
    if (e.properties.empty()) continue;
    for (std::size_t row = 0; row < e.count; ++row) {
      bool first = true;
      for (const Property& p : e.properties) {
        auto put = [&](Type t, double v) {
          if (ascii) {
            if (!first) out += ' ';
            append_ascii(out, t, v);
          } else {
            store_value(out, t, v, swap);
          }
          first = false;
        };
        if (!p.is_list) {
          put(p.type, p.values[row]);
          continue;
        }
        const std::size_t n = p.list_size(row);
        check_fits(p.count_type, double(n), e, p, "list length");
        put(p.count_type, double(n));
        for (std::size_t k = p.offsets[row]; k < p.offsets[row + 1]; ++k) put(p.type, p.values[k]);
      }
      if (ascii) out += '\n';
    }
  }
  return out;
}

}  // namespace tec::ply
