#pragma once
// Reads back the VTK XML files that io/vtk.hpp writes (ascii, inline binary or raw appended data,
// uncompressed or zlib-compressed as vtkZLibDataCompressor writes it, UInt32 or UInt64 headers,
// either byte order), so that tests can check extents, names and values. Not a general VTK
// reader: no base64-encoded appended data, no LZ4/LZMA. zlib needs LBDEM_HAVE_ZLIB (see
// io/vtk.hpp); without it a compressed file is an InputError. Values come back as double (exact
// for every float, for doubles, and for integers below 2^53).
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
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"

#if defined(LBDEM_HAVE_ZLIB)
#include <zlib.h>
#endif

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

/// What every array of one file shares: byte order, header word size, compression and the raw
/// bytes of the <AppendedData> block (empty when there is none).
struct VtkLayout {
  bool swap = false;
  bool header64 = false;
  bool zlib = false;
  bool has_appended = false;
  std::string_view appended;
  [[nodiscard]] std::size_t word() const { return header64 ? 8 : 4; }
  [[nodiscard]] std::uint64_t word_at(const unsigned char* p) const {
    return header64 ? load<std::uint64_t>(p, swap) : load<std::uint32_t>(p, swap);
  }
};

/// Appends the values of `nbytes` raw bytes of VTK type `type` to `out`.
inline void decode_values(const std::string& name, const std::string& type, const unsigned char* d,
                          std::uint64_t nbytes, bool swap, std::vector<double>& out) {
  auto read_all = [&](auto tag) {
    using T = decltype(tag);
    out.reserve(out.size() + static_cast<std::size_t>(nbytes / sizeof(T)));
    for (std::uint64_t k = 0; k + sizeof(T) <= nbytes; k += sizeof(T))
      out.push_back(load_as_double<T>(d + k, swap));
  };
  if (type == "Float32")
    read_all(float{});
  else if (type == "Float64")
    read_all(double{});
  else if (type == "Int32")
    read_all(std::int32_t{});
  else if (type == "Int64")
    read_all(std::int64_t{});
  else if (type == "UInt8")
    read_all(std::uint8_t{});
  else if (type == "UInt32")
    read_all(std::uint32_t{});
  else if (type == "UInt64")
    read_all(std::uint64_t{});
  else
    throw InputError("lbdem: VTK array '" + name + "' has unsupported type " + type);
}

/// The compression header of a zlib-compressed array: block count, block size, partial last
/// block size (0: the last block is full), compressed size of each block.
struct ZlibHeader {
  std::uint64_t blocks = 0, block_size = 0, last = 0;
  std::vector<std::uint64_t> sizes;
  [[nodiscard]] std::uint64_t raw_size(std::uint64_t k) const {
    return k + 1 == blocks && last != 0 ? last : block_size;
  }
};

/// Reads the compression header at `p` (`avail` bytes there); `used` gets its length in bytes.
inline ZlibHeader read_zlib_header(const std::string& name, const unsigned char* p,
                                   std::size_t avail, const VtkLayout& lay, std::size_t& used) {
  const std::size_t w = lay.word();
  require(avail >= 3 * w, "VTK array '", name, "': compressed data shorter than its header (",
          avail, " bytes, at least ", 3 * w, " needed)");
  ZlibHeader h;
  h.blocks = lay.word_at(p), h.block_size = lay.word_at(p + w), h.last = lay.word_at(p + 2 * w);
  require(h.blocks <= (avail - 3 * w) / w, "VTK array '", name, "': compression header lists ",
          h.blocks, " blocks, only room for ", (avail - 3 * w) / w);
  require(h.blocks == 0 || h.block_size > 0, "VTK array '", name,
          "': compression header has block size 0");
  require(h.last <= h.block_size, "VTK array '", name, "': partial last block of ", h.last,
          " bytes is larger than the block size ", h.block_size);
  h.sizes.resize(static_cast<std::size_t>(h.blocks));
  for (std::size_t k = 0; k < h.sizes.size(); ++k) h.sizes[k] = lay.word_at(p + (3 + k) * w);
  used = (3 + static_cast<std::size_t>(h.blocks)) * w;
  return h;
}

/// Inflates the blocks at `p` (`avail` bytes) that header `h` describes.
inline std::vector<unsigned char> inflate_blocks(const std::string& name, const ZlibHeader& h,
                                                 const unsigned char* p, std::size_t avail) {
#if defined(LBDEM_HAVE_ZLIB)
  std::uint64_t total = 0, packed = 0;
  for (std::uint64_t k = 0; k < h.blocks; ++k) {
    const std::uint64_t c = h.sizes[static_cast<std::size_t>(k)];
    require(c <= avail - packed, "VTK array '", name, "': compressed block ", k, " of ", c,
            " bytes runs past the data (", avail - packed, " bytes left)");
    // deflate expands at most 1032:1; a larger claim is a corrupt header, not a real block.
    require(h.raw_size(k) <= 1032 * c + 64, "VTK array '", name, "': block ", k, " claims ",
            h.raw_size(k), " bytes from ", c, " compressed bytes");
    packed += c;
    total += h.raw_size(k);
  }
  std::vector<unsigned char> out(static_cast<std::size_t>(total));
  std::uint64_t at = 0, from = 0;
  for (std::uint64_t k = 0; k < h.blocks; ++k) {
    const std::uint64_t c = h.sizes[static_cast<std::size_t>(k)];
    uLongf len = static_cast<uLongf>(h.raw_size(k));
    const int rc = uncompress(out.data() + at, &len, p + from, static_cast<uLong>(c));
    require(rc == Z_OK && len == h.raw_size(k), "VTK array '", name, "': block ", k,
            " does not inflate to ", h.raw_size(k), " bytes (zlib code ", rc, ", ", len, " bytes)");
    at += h.raw_size(k), from += c;
  }
  return out;
#else
  (void)h, (void)p, (void)avail;
  throw InputError("lbdem: VTK array '" + name +
                   "' is zlib-compressed, but lbdem was built without zlib (LBDEM_HAVE_ZLIB "
                   "undefined; Debian: apt-get install zlib1g-dev, then reconfigure)");
#endif
}

inline std::uint64_t parse_offset(const std::string& name, const std::string& text) {
  std::uint64_t v = 0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, v);
  require(r.ec == std::errc() && r.ptr == e, "VTK array '", name, "': offset '", text,
          "' is not a non-negative integer");
  return v;
}

inline void decode_array(const XmlElement& el, const std::string& section, const VtkLayout& lay,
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
  const std::size_t w = lay.word();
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
  } else if (format == "binary" && lay.zlib) {
    // Two base64 streams, as VTK writes them: the compression header, then the blocks.
    std::string t;
    t.reserve(el.text.size());
    for (const char c : el.text)
      if (c != ' ' && c != '\n' && c != '\r' && c != '\t') t += c;
    const std::string_view text(t);
    const auto first = base64_decode(text.substr(0, std::min<std::size_t>(text.size(), 4 * w)));
    require(first.size() >= 3 * w, "VTK array '", a.name,
            "': compressed data shorter than its header");
    const std::uint64_t blocks = lay.word_at(first.data());
    require(blocks <= text.size() / w, "VTK array '", a.name, "': compression header lists ",
            blocks, " blocks, more than the text can hold");
    const std::size_t head_chars = 4 * (((3 + static_cast<std::size_t>(blocks)) * w + 2) / 3);
    require(head_chars <= text.size(), "VTK array '", a.name,
            "': compressed data shorter than its header");
    const auto head = base64_decode(text.substr(0, head_chars));
    std::size_t used = 0;
    const ZlibHeader h = read_zlib_header(a.name, head.data(), head.size(), lay, used);
    const auto body = base64_decode(text.substr(head_chars));
    const auto raw = inflate_blocks(a.name, h, body.data(), body.size());
    decode_values(a.name, a.type, raw.data(), raw.size(), lay.swap, a.values);
  } else if (format == "binary") {
    const std::vector<unsigned char> raw = base64_decode(el.text);
    require(raw.size() >= w, "VTK array '", a.name, "': binary data shorter than its header");
    const std::uint64_t nbytes = lay.word_at(raw.data());
    require(nbytes <= raw.size() - w, "VTK array '", a.name, "': header says ", nbytes,
            " bytes, only ", raw.size() - w, " present");
    decode_values(a.name, a.type, raw.data() + w, nbytes, lay.swap, a.values);
  } else if (format == "appended") {
    require(lay.has_appended, "VTK array '", a.name,
            "' is appended, but the file has no <AppendedData encoding=\"raw\"> block");
    const std::uint64_t off = parse_offset(a.name, el.attribute("offset"));
    const std::string_view blob = lay.appended;
    require(off <= blob.size(), "VTK array '", a.name, "': offset ", off,
            " is past the appended data (", blob.size(), " bytes)");
    const auto* p = reinterpret_cast<const unsigned char*>(blob.data()) + off;
    const std::size_t avail = blob.size() - static_cast<std::size_t>(off);
    if (lay.zlib) {
      std::size_t used = 0;
      const ZlibHeader h = read_zlib_header(a.name, p, avail, lay, used);
      const auto raw = inflate_blocks(a.name, h, p + used, avail - used);
      decode_values(a.name, a.type, raw.data(), raw.size(), lay.swap, a.values);
    } else {
      require(avail >= w, "VTK array '", a.name, "': appended data at offset ", off,
              " shorter than its header");
      const std::uint64_t nbytes = lay.word_at(p);
      require(nbytes <= avail - w, "VTK array '", a.name, "': header at offset ", off, " says ",
              nbytes, " bytes, only ", avail - w, " present");
      decode_values(a.name, a.type, p + w, nbytes, lay.swap, a.values);
    }
  } else {
    throw InputError("lbdem: VTK array '" + a.name + "' uses format '" + format +
                     "': only ascii, binary and appended are read");
  }
  require(a.values.size() % static_cast<std::size_t>(a.components) == 0, "VTK array '", a.name,
          "': ", a.values.size(), " values is not a multiple of ", a.components, " components");
  out.arrays.push_back(std::move(a));
}

inline void collect_arrays(const XmlElement& el, const std::string& section, const VtkLayout& lay,
                           VtkFile& out) {
  for (const auto& c : el.children) {
    if (c.name == "DataArray") {
      decode_array(c, section, lay, out);
    } else {
      collect_arrays(c, c.name, lay, out);
    }
  }
}

}  // namespace detail

/// Parses VTK XML text (ascii, inline binary or raw appended DataArrays, uncompressed or
/// zlib-compressed).
inline VtkFile parse_vtk(std::string_view text) {
  // Raw appended bytes may hold anything, '<' included: cut them out before the XML parse and
  // parse the markup around them.
  detail::VtkLayout lay;
  std::string markup;
  const auto tag = text.find("<AppendedData");
  if (tag != std::string_view::npos) {
    const auto gt = text.find('>', tag);
    require(gt != std::string_view::npos, "VTK file: unterminated <AppendedData> tag");
    const auto us = text.find('_', gt);
    require(us != std::string_view::npos, "VTK file: <AppendedData> has no '_' before its data");
    for (auto k = gt + 1; k < us; ++k) {
      require(text[k] == ' ' || text[k] == '\n' || text[k] == '\r' || text[k] == '\t',
              "VTK file: text before the '_' of <AppendedData> at byte ", k);
    }
    const auto end = text.rfind("</AppendedData>");
    require(end != std::string_view::npos && end > us, "VTK file: <AppendedData> is not closed");
    lay.has_appended = true;
    lay.appended = text.substr(us + 1, end - us - 1);
    markup.reserve(us + text.size() - end);
    markup.append(text.substr(0, us));
    markup.append(text.substr(end));
  }
  VtkFile f;
  f.root = detail::XmlParser(tag == std::string_view::npos ? text : std::string_view(markup))
               .parse_document();
  require(f.root.name == "VTKFile", "not a VTK XML file: root element is <", f.root.name, ">");
  const bool little =
      !f.root.has_attribute("byte_order") || f.root.attribute("byte_order") == "LittleEndian";
  lay.swap = little != (std::endian::native == std::endian::little);
  lay.header64 = f.root.has_attribute("header_type") && f.root.attribute("header_type") == "UInt64";
  if (f.root.has_attribute("compressor")) {
    const std::string& c = f.root.attribute("compressor");
    require(c == "vtkZLibDataCompressor" || c.empty(), "VTK file: compressor '", c,
            "' is not read; only vtkZLibDataCompressor");
    lay.zlib = !c.empty();
  }
  if (lay.has_appended) {
    const auto& ad = f.root.child("AppendedData");
    const std::string enc = ad.has_attribute("encoding") ? ad.attribute("encoding") : "";
    require(enc == "raw", "VTK file: <AppendedData encoding=\"", enc,
            "\"> is not read; only encoding=\"raw\"");
  }
  detail::collect_arrays(f.root, "VTKFile", lay, f);
  return f;
}

inline VtkFile read_vtk(const std::filesystem::path& path) {
  std::ifstream is(path, std::ios::binary);
  require(static_cast<bool>(is), "cannot open '", path.string(), "' for reading");
  const std::string text((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
  return parse_vtk(text);
}

}  // namespace lbdem::io
