#pragma once
// Reads back the VTK XML files that io/vtk.hpp writes (ascii or inline binary, UInt32 or UInt64
// headers, either byte order), so that tests can check extents, names and values. Not a general
// VTK reader: no appended or compressed data. Values come back as double (exact for every
// float, for doubles, and for integers below 2^53).
//
//   io::VtkFile f = io::read_vtk(dir / "fluid_000100.vti");
//   f.piece().attribute("Extent");                       // "0 63 0 63 0 0"
//   const auto& rho = f.array("PointData", "density");   // rho.values, rho.components
#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"

namespace lbdem::io {

/// An XML element: name, attributes in document order, child elements and text content.
struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<XmlElement> children;
  std::string text;

  [[nodiscard]] bool has_attribute(std::string_view key) const {
    return std::any_of(attributes.begin(), attributes.end(),
                       [&](const auto& a) { return a.first == key; });
  }
  [[nodiscard]] const std::string& attribute(std::string_view key) const {
    for (const auto& a : attributes) {
      if (a.first == key) return a.second;
    }
    throw InputError("lbdem: XML element <" + name + "> has no attribute '" + std::string(key) +
                     "'");
  }
  /// The first child named `child`; InputError if there is none.
  [[nodiscard]] const XmlElement& child(std::string_view child_name) const {
    for (const auto& c : children) {
      if (c.name == child_name) return c;
    }
    throw InputError("lbdem: XML element <" + name + "> has no child <" + std::string(child_name) +
                     ">");
  }
  [[nodiscard]] bool has_child(std::string_view child_name) const {
    return std::any_of(children.begin(), children.end(),
                       [&](const auto& c) { return c.name == child_name; });
  }
};

namespace detail {

/// A small non-validating XML parser: elements (nested at most 256 deep), attributes, text,
/// comments, the <?xml?> declaration and the five predefined entities. Enough for VTK files.
class XmlParser {
 public:
  explicit XmlParser(std::string_view s) : s_(s) {}

  XmlElement parse_document() {
    skip_misc();
    XmlElement root = element(0);
    skip_misc();
    if (pos_ != s_.size()) fail("text after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(message("lbdem: XML parse error at byte ", pos_, ": ", what));
  }
  void skip_ws() {
    while (pos_ < s_.size() && std::string_view(" \t\r\n").find(s_[pos_]) != std::string_view::npos)
      ++pos_;
  }
  bool starts(std::string_view w) const { return s_.substr(pos_, w.size()) == w; }
  void skip_past(std::string_view w) {
    const auto e = s_.find(w, pos_);
    if (e == std::string_view::npos) fail("missing '" + std::string(w) + "'");
    pos_ = e + w.size();
  }
  void skip_misc() {
    for (;;) {
      skip_ws();
      if (starts("<?")) {
        skip_past("?>");
      } else if (starts("<!--")) {
        skip_past("-->");
      } else {
        return;
      }
    }
  }
  std::string name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() &&
           std::string_view(" \t\r\n/>=").find(s_[pos_]) == std::string_view::npos)
      ++pos_;
    if (pos_ == b) fail("expected a name");
    return std::string(s_.substr(b, pos_ - b));
  }
  static std::string unescape(std::string_view t) {
    std::string out;
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (t[k] != '&') {
        out += t[k];
        continue;
      }
      const auto semi = t.find(';', k);
      if (semi == std::string_view::npos) {
        throw InputError("lbdem: XML: '&' without its ';' in '" + std::string(t.substr(k, 16)) +
                         "'");
      }
      const std::string_view ent = t.substr(k + 1, semi - k - 1);
      if (ent == "amp")
        out += '&';
      else if (ent == "lt")
        out += '<';
      else if (ent == "gt")
        out += '>';
      else if (ent == "quot")
        out += '"';
      else if (ent == "apos")
        out += '\'';
      else
        throw InputError("lbdem: XML: unknown entity '&" + std::string(ent) + ";'");
      k = semi;
    }
    return out;
  }
  XmlElement element(int depth) {
    if (depth > max_depth) fail("elements nested deeper than " + std::to_string(max_depth));
    if (!starts("<")) fail("expected '<'");
    ++pos_;
    XmlElement el;
    el.name = name();
    for (;;) {
      skip_ws();
      if (starts("/>")) {
        pos_ += 2;
        return el;
      }
      if (starts(">")) {
        ++pos_;
        break;
      }
      std::string key = name();
      skip_ws();
      if (!starts("=")) fail("expected '=' after attribute " + key);
      ++pos_;
      skip_ws();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("expected a quote");
      const char q = s_[pos_++];
      const auto e = s_.find(q, pos_);
      if (e == std::string_view::npos) fail("unterminated attribute value");
      el.attributes.emplace_back(std::move(key), unescape(s_.substr(pos_, e - pos_)));
      pos_ = e + 1;
    }
    // Content: text and child elements until the matching end tag.
    for (;;) {
      const auto lt = s_.find('<', pos_);
      if (lt == std::string_view::npos) fail("missing </" + el.name + ">");
      el.text += unescape(s_.substr(pos_, lt - pos_));
      pos_ = lt;
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("</")) {
        pos_ += 2;
        if (name() != el.name) fail("mismatched end tag for <" + el.name + ">");
        skip_ws();
        if (!starts(">")) fail("expected '>'");
        ++pos_;
        return el;
      } else {
        el.children.push_back(element(depth + 1));
      }
    }
  }

  static constexpr int max_depth = 256;  // VTK files nest about 5 deep; bounds the recursion
  std::string_view s_;
  std::size_t pos_ = 0;
};

inline std::vector<unsigned char> base64_decode(std::string_view text) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  unsigned acc = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=' || c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    const int v = val(c);
    if (v < 0) throw InputError(std::string("lbdem: invalid base64 character '") + c + "'");
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFFu));
    }
  }
  return out;
}

}  // namespace detail

/// One DataArray read back: where it was (PointData, CellData, Points, Verts…), its name, type,
/// component count and values (tuple-major).
struct VtkArrayData {
  std::string section;
  std::string name;
  std::string type;
  int components = 1;
  std::vector<double> values;
  [[nodiscard]] std::size_t tuples() const {
    return values.size() / static_cast<std::size_t>(components);
  }
};

struct VtkFile {
  XmlElement root;                   // <VTKFile>
  std::vector<VtkArrayData> arrays;  // every DataArray in document order

  [[nodiscard]] const std::string& type() const { return root.attribute("type"); }
  /// The dataset element (<ImageData>, <PolyData>, …).
  [[nodiscard]] const XmlElement& dataset() const { return root.child(type()); }
  [[nodiscard]] const XmlElement& piece() const { return dataset().child("Piece"); }
  [[nodiscard]] const VtkArrayData& array(std::string_view section, std::string_view name) const {
    for (const auto& a : arrays) {
      if (a.section == section && a.name == name) return a;
    }
    throw InputError("lbdem: VTK file has no array '" + std::string(name) + "' in " +
                     std::string(section));
  }
  [[nodiscard]] bool has_array(std::string_view section, std::string_view name) const {
    return std::any_of(arrays.begin(), arrays.end(),
                       [&](const auto& a) { return a.section == section && a.name == name; });
  }
};

namespace detail {

template <class T>
T load(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}
template <class T>
double load_as_double(const unsigned char* p, bool swap) {
  return static_cast<double>(load<T>(p, swap));
}

inline void decode_array(const XmlElement& el, const std::string& section, bool swap, bool header64,
                         VtkFile& out) {
  VtkArrayData a;
  a.section = section;
  a.name = el.has_attribute("Name") ? el.attribute("Name") : std::string();
  a.type = el.attribute("type");
  if (el.has_attribute("NumberOfComponents")) {
    const std::string& text = el.attribute("NumberOfComponents");
    const auto r = std::from_chars(text.data(), text.data() + text.size(), a.components);
    require(r.ec == std::errc{} && r.ptr == text.data() + text.size() && a.components >= 1,
            "VTK array '", a.name, "': NumberOfComponents=\"", text, "\" is not an integer >= 1");
  }
  const std::string format = el.has_attribute("format") ? el.attribute("format") : "ascii";
  if (format == "ascii") {
    const char* p = el.text.data();
    const char* end = p + el.text.size();
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t')) ++p;
      if (p == end) break;
      const char* q = p;
      while (q < end && !(*q == ' ' || *q == '\n' || *q == '\r' || *q == '\t')) ++q;
      // Float32 text is the shortest *float* representation: read it as a float. from_chars
      // reads subnormals (which the writer writes) and nan/inf; a leading '+' is skipped.
      const char* b = (*p == '+' && q - p > 1) ? p + 1 : p;
      double v = 0;
      std::from_chars_result r{};
      if (a.type == "Float32") {
        float f = 0;
        r = std::from_chars(b, q, f);
        v = f;
      } else {
        r = std::from_chars(b, q, v);
      }
      require(r.ec == std::errc{} && r.ptr == q, "VTK array '", a.name, "': '",
              std::string_view(p, static_cast<std::size_t>(q - p)), "' is not a ",
              a.type == "Float32" ? "Float32" : "number",
              r.ec == std::errc::result_out_of_range ? " (out of range)" : "");
      a.values.push_back(v);
      p = q;
    }
  } else if (format == "binary") {
    const std::vector<unsigned char> raw = base64_decode(el.text);
    const std::size_t hs = header64 ? 8 : 4;
    require(raw.size() >= hs, "VTK array '", a.name, "': binary data shorter than its header");
    const std::uint64_t nbytes =
        header64 ? load<std::uint64_t>(raw.data(), swap) : load<std::uint32_t>(raw.data(), swap);
    require(nbytes <= raw.size() - hs, "VTK array '", a.name, "': header says ", nbytes,
            " bytes, only ", raw.size() - hs, " present");
    const unsigned char* d = raw.data() + hs;
    auto read_all = [&](auto tag, std::size_t sz) {
      using T = decltype(tag);
      for (std::uint64_t k = 0; k + sz <= nbytes; k += sz) {
        a.values.push_back(load_as_double<T>(d + k, swap));
      }
    };
    if (a.type == "Float32")
      read_all(float{}, 4);
    else if (a.type == "Float64")
      read_all(double{}, 8);
    else if (a.type == "Int32")
      read_all(std::int32_t{}, 4);
    else if (a.type == "Int64")
      read_all(std::int64_t{}, 8);
    else if (a.type == "UInt8")
      read_all(std::uint8_t{}, 1);
    else if (a.type == "UInt32")
      read_all(std::uint32_t{}, 4);
    else if (a.type == "UInt64")
      read_all(std::uint64_t{}, 8);
    else
      throw InputError("lbdem: VTK array '" + a.name + "' has unsupported type " + a.type);
  } else {
    throw InputError("lbdem: VTK array '" + a.name + "' uses format '" + format +
                     "': only ascii and inline binary are read");
  }
  require(a.values.size() % static_cast<std::size_t>(a.components) == 0, "VTK array '", a.name,
          "': ", a.values.size(), " values is not a multiple of ", a.components, " components");
  out.arrays.push_back(std::move(a));
}

inline void collect_arrays(const XmlElement& el, const std::string& section, bool swap,
                           bool header64, VtkFile& out) {
  for (const auto& c : el.children) {
    if (c.name == "DataArray") {
      decode_array(c, section, swap, header64, out);
    } else {
      collect_arrays(c, c.name, swap, header64, out);
    }
  }
}

}  // namespace detail

/// Parses VTK XML text (ascii or inline-binary DataArrays).
inline VtkFile parse_vtk(std::string_view text) {
  VtkFile f;
  f.root = detail::XmlParser(text).parse_document();
  require(f.root.name == "VTKFile", "not a VTK XML file: root element is <", f.root.name, ">");
  const bool little =
      !f.root.has_attribute("byte_order") || f.root.attribute("byte_order") == "LittleEndian";
  const bool swap = little != (std::endian::native == std::endian::little);
  const bool header64 =
      f.root.has_attribute("header_type") && f.root.attribute("header_type") == "UInt64";
  detail::collect_arrays(f.root, "VTKFile", swap, header64, f);
  return f;
}

inline VtkFile read_vtk(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  require(static_cast<bool>(is), "cannot open '", path.string(), "' for reading");
  const std::string text((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
  return parse_vtk(text);
}

}  // namespace lbdem::io
