#pragma once
// The encodings of lbdem's VTK XML writers (vtk.hpp): the options, the element types, and the
// array views with their raw, base64 and zlib encoders that ImageData and PolyData write through.
//
// Formats (VtkOptions::format), all VTK's own layouts (version="1.0"), read by ParaView ≥ 5 /
// VTK ≥ 6:
//   appended (default): every DataArray is `format="appended" offset="…"` into one
//     `<AppendedData encoding="raw">` block after `_` at the end of the file, each array there
//     as [byte count][raw data]: no encoding, the smallest and fastest uncompressed output;
//   binary: each DataArray inline as base64 of [byte count][raw data] (4/3 of the raw size);
//   ascii: text, for reading by eye.
// The byte count is a UInt32 or UInt64 as the VTKFile header_type says (UInt64 by default, no
// 4 GiB limit). VtkCompression::zlib (binary and appended) compresses each array in blocks as
// vtkZLibDataCompressor does: header [nblocks][block size][size of a partial last block or 0]
// [compressed size of each block], then the blocks, each a zlib stream. It needs zlib at build
// time: the lbdem CMake target defines LBDEM_HAVE_ZLIB and links ZLIB::ZLIB when zlib is found
// (option LBDEM_WITH_ZLIB); without it, asking for zlib is an InputError. LBDEM_HAVE_ZLIB must be
// the same in every translation unit of a program (the CMake target sees to that).
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "lbdem/core/error.hpp"
#include "lbdem/core/types.hpp"

#if defined(LBDEM_HAVE_ZLIB)
#include <zlib.h>
#endif

namespace lbdem::io {

enum class VtkFormat { ascii, binary, appended };
enum class VtkHeaderType { uint32, uint64 };
enum class VtkCompression { none, zlib };

struct VtkOptions {
  VtkFormat format = VtkFormat::appended;
  VtkHeaderType header = VtkHeaderType::uint64;       ///< binary and appended
  VtkCompression compression = VtkCompression::none;  ///< binary and appended
  int zlib_level = 1;                                 ///< 1 (fastest) … 9 (smallest)
  std::uint64_t block_size = 32768;                   ///< uncompressed bytes per zlib block
};

/// Whether this build can write and read zlib-compressed VTK data (LBDEM_HAVE_ZLIB).
inline constexpr bool vtk_zlib_available =
#if defined(LBDEM_HAVE_ZLIB)
    true;
#else
    false;
#endif

/// Where image-data values live: on the grid points, or one per cell between them.
enum class Centering { point, cell };

/// Element types a VTK array can be written from.
template <class T>
concept VtkScalar =
    std::same_as<T, float> || std::same_as<T, double> || std::same_as<T, std::int32_t> ||
    std::same_as<T, std::int64_t> || std::same_as<T, long long> || std::same_as<T, std::uint8_t> ||
    std::same_as<T, std::uint32_t> || std::same_as<T, std::uint64_t>;

namespace detail {

enum class VtkType { float32, float64, int32, int64, uint8, uint32, uint64 };

template <VtkScalar T>
constexpr VtkType vtk_type_of() {
  if constexpr (std::is_same_v<T, float>) return VtkType::float32;
  if constexpr (std::is_same_v<T, double>) return VtkType::float64;
  if constexpr (std::is_same_v<T, std::int32_t>) return VtkType::int32;
  if constexpr (std::is_same_v<T, std::uint8_t>) return VtkType::uint8;
  if constexpr (std::is_same_v<T, std::uint32_t>) return VtkType::uint32;
  if constexpr (std::is_same_v<T, std::uint64_t>) return VtkType::uint64;
  return VtkType::int64;  // int64_t and long long
}

/// Calls f(T{}) with the C++ type of a VtkType.
template <class F>
decltype(auto) visit_type(VtkType t, F&& f) {
  switch (t) {
    case VtkType::float32:
      return f(float{});
    case VtkType::float64:
      return f(double{});
    case VtkType::int32:
      return f(std::int32_t{});
    case VtkType::int64:
      return f(std::int64_t{});
    case VtkType::uint8:
      return f(std::uint8_t{});
    case VtkType::uint32:
      return f(std::uint32_t{});
    case VtkType::uint64:
      return f(std::uint64_t{});
  }
  return f(double{});
}

inline const char* vtk_type_name(VtkType t) {
  constexpr const char* names[] = {"Float32", "Float64", "Int32", "Int64",
                                   "UInt8",   "UInt32",  "UInt64"};
  return names[static_cast<int>(t)];
}

inline std::size_t vtk_type_size(VtkType t) {
  return visit_type(t, [](auto v) { return sizeof(v); });
}

/// A non-owning view of one array: `components` component pointers, each with a stride in
/// elements; a null component reads as zero. `owned` holds arrays the writer generates itself.
struct VtkArrayView {
  std::string name;
  VtkType type = VtkType::float64;
  int components = 1;
  index_t tuples = 0;
  std::vector<const void*> comp;
  std::vector<index_t> stride;
  std::vector<std::int64_t> owned;  // generated data (poly-data connectivity/offsets)

  /// Copies element (i, c) as raw bytes to `dst` (vtk_type_size bytes).
  void copy_element(index_t i, int c, unsigned char* dst) const {
    const std::size_t sz = vtk_type_size(type);
    const void* p = comp[static_cast<std::size_t>(c)];
    if (p == nullptr) {
      std::memset(dst, 0, sz);
      return;
    }
    const auto* base = static_cast<const unsigned char*>(p);
    std::memcpy(dst, base + static_cast<std::size_t>(i * stride[static_cast<std::size_t>(c)]) * sz,
                sz);
  }

  /// Element (i, c) as text for the ascii format (shortest round-trip representation).
  void append_text(index_t i, int c, std::string& out) const {
    unsigned char raw[8];
    copy_element(i, c, raw);
    char buf[40];
    const char* end = visit_type(type, [&](auto tag) {
      using T = decltype(tag);
      T v;
      std::memcpy(&v, raw, sizeof(T));
      // Print bytes as numbers, not characters.
      using P = std::conditional_t<std::is_same_v<T, std::uint8_t>, unsigned, T>;
      return std::to_chars(buf, buf + sizeof buf, static_cast<P>(v)).ptr;
    });
    out.append(buf, static_cast<std::size_t>(end - buf));
  }
};

template <VtkScalar T>
VtkArrayView make_view(std::string name, int components, index_t tuples,
                       std::vector<const void*> comp, std::vector<index_t> stride) {
  VtkArrayView v;
  v.name = std::move(name);
  v.type = vtk_type_of<T>();
  v.components = components;
  v.tuples = tuples;
  v.comp = std::move(comp);
  v.stride = std::move(stride);
  return v;
}

/// Interleaved data with `given` components per tuple, written with `written` components
/// (padding with zeros when written > given).
template <VtkScalar T>
VtkArrayView interleaved(std::string name, const T* data, int given, int written, index_t tuples) {
  require(data != nullptr || tuples == 0, "VTK array '", name, "' has a null data pointer");
  require(given >= 1 && given <= written, "VTK array '", name, "': ", given,
          " components given, at most ", written, " allowed");
  std::vector<const void*> comp(static_cast<std::size_t>(written), nullptr);
  std::vector<index_t> stride(static_cast<std::size_t>(written), given);
  if (data != nullptr) {  // null + c is undefined even for no tuples
    for (int c = 0; c < given; ++c) comp[static_cast<std::size_t>(c)] = data + c;
  }
  return make_view<T>(std::move(name), written, tuples, std::move(comp), std::move(stride));
}

template <VtkScalar T>
VtkArrayView soa3(std::string name, const std::array<const T*, 3>& c, index_t tuples) {
  require(c[0] != nullptr || c[1] != nullptr || c[2] != nullptr || tuples == 0, "VTK vector '",
          name, "' has only null component pointers");
  return make_view<T>(std::move(name), 3, tuples, {c[0], c[1], c[2]}, {1, 1, 1});
}

inline std::string xml_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Streams base64 (RFC 4648, with padding) to an ostream in chunks.
class Base64Stream {
 public:
  explicit Base64Stream(std::ostream& os) : os_(os) {}
  void put(const unsigned char* p, std::size_t n) {
    std::size_t k = 0;
    while (npending_ > 0 && npending_ < 3 && k < n) pending_[npending_++] = p[k++];
    if (npending_ == 3) {
      emit3(pending_);
      npending_ = 0;
    }
    // Whole triples straight from the input, in blocks so that out_ stays small.
    while (n - k >= 3) {
      const std::size_t triples = std::min<std::size_t>((n - k) / 3, 1u << 14);
      out_.reserve(out_.size() + 4 * triples);
      for (std::size_t t = 0; t < triples; ++t, k += 3) emit3(p + k);
      if (out_.size() > (1u << 16)) flush_text();
    }
    while (k < n) pending_[npending_++] = p[k++];
  }
  void finish() {
    static constexpr char tab[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    if (npending_ > 0) {
      const unsigned a = pending_[0], b = npending_ > 1 ? pending_[1] : 0u;
      out_ += tab[a >> 2];
      out_ += tab[((a & 3u) << 4) | (b >> 4)];
      out_ += npending_ > 1 ? tab[(b & 15u) << 2] : '=';
      out_ += '=';
      npending_ = 0;
    }
    flush_text();
  }

 private:
  void emit3(const unsigned char* t) {
    static constexpr char tab[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const unsigned a = t[0], b = t[1], c = t[2];
    out_ += tab[a >> 2];
    out_ += tab[((a & 3u) << 4) | (b >> 4)];
    out_ += tab[((b & 15u) << 2) | (c >> 6)];
    out_ += tab[c & 63u];
  }
  void flush_text() {
    os_.write(out_.data(), static_cast<std::streamsize>(out_.size()));
    out_.clear();
  }
  std::ostream& os_;
  std::string out_;
  unsigned char pending_[3] = {0, 0, 0};
  std::size_t npending_ = 0;
};

/// Calls put(bytes, count) with the raw bytes of array `a` in order (tuple-major), straight from
/// the caller's memory when it is one contiguous array, else through a buffer of 4096 tuples.
template <class Put>
void for_each_chunk(const VtkArrayView& a, Put&& put) {
  const std::size_t sz = vtk_type_size(a.type);
  const std::uint64_t nbytes =
      static_cast<std::uint64_t>(a.tuples) * static_cast<std::uint64_t>(a.components) * sz;
  if (nbytes == 0) return;
  const bool contiguous = a.components == 1 && a.comp[0] != nullptr && a.stride[0] == 1;
  if (contiguous) {
    put(static_cast<const unsigned char*>(a.comp[0]), static_cast<std::size_t>(nbytes));
    return;
  }
  constexpr index_t chunk = 4096;
  std::vector<unsigned char> buf(static_cast<std::size_t>(a.components) * sz * chunk);
  for (index_t i0 = 0; i0 < a.tuples; i0 += chunk) {
    const index_t i1 = std::min<index_t>(a.tuples, i0 + chunk);
    unsigned char* d = buf.data();
    for (index_t i = i0; i < i1; ++i) {
      for (int c = 0; c < a.components; ++c, d += sz) a.copy_element(i, c, d);
    }
    put(buf.data(), static_cast<std::size_t>(d - buf.data()));
  }
}

inline std::uint64_t byte_count(const VtkArrayView& a) {
  return static_cast<std::uint64_t>(a.tuples) * static_cast<std::uint64_t>(a.components) *
         vtk_type_size(a.type);
}

/// Appends one header word (UInt32 or UInt64 as the file's header_type) to `out`.
inline void put_word(std::vector<unsigned char>& out, std::uint64_t v, VtkHeaderType h,
                     const std::string& name) {
  if (h == VtkHeaderType::uint32) {
    require(v <= 0xFFFFFFFFull, "VTK array '", name, "': ", v,
            " bytes do not fit a UInt32 header: use VtkHeaderType::uint64");
    const auto w = static_cast<std::uint32_t>(v);
    const auto* p = reinterpret_cast<const unsigned char*>(&w);
    out.insert(out.end(), p, p + sizeof w);
  } else {
    const auto* p = reinterpret_cast<const unsigned char*>(&v);
    out.insert(out.end(), p, p + sizeof v);
  }
}

/// One array compressed as vtkZLibDataCompressor does: `header` = [nblocks][block size][partial
/// last block size, 0 if the last is full][compressed size of each block], `data` the blocks.
struct Packed {
  std::vector<unsigned char> header;
  std::vector<unsigned char> data;
  [[nodiscard]] std::uint64_t size() const { return header.size() + data.size(); }
};

inline Packed zlib_pack(const VtkArrayView& a, const VtkOptions& opt) {
#if defined(LBDEM_HAVE_ZLIB)
  const std::uint64_t total = byte_count(a);
  const std::uint64_t bs = opt.block_size;
  const std::uint64_t nblocks = (total + bs - 1) / bs;
  std::vector<std::uint64_t> sizes;
  sizes.reserve(static_cast<std::size_t>(nblocks));
  Packed p;
  p.data.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(total / 2 + 64, 1ull << 30)));
  const uLong bound = compressBound(static_cast<uLong>(bs));
  std::vector<unsigned char> block;  // a block being gathered from smaller chunks
  block.reserve(static_cast<std::size_t>(bs));
  auto deflate_block = [&](const unsigned char* src, std::size_t n) {
    const std::size_t at = p.data.size();
    p.data.resize(at + static_cast<std::size_t>(bound));
    uLongf len = bound;
    const int rc = compress2(p.data.data() + at, &len, src, static_cast<uLong>(n), opt.zlib_level);
    require(rc == Z_OK, "VTK array '", a.name, "': zlib compress2 failed with code ", rc);
    p.data.resize(at + static_cast<std::size_t>(len));
    sizes.push_back(static_cast<std::uint64_t>(len));
  };
  for_each_chunk(a, [&](const unsigned char* src, std::size_t n) {
    while (n > 0) {
      if (block.empty() && n >= bs) {  // whole blocks straight from the source
        deflate_block(src, static_cast<std::size_t>(bs));
        src += bs, n -= static_cast<std::size_t>(bs);
        continue;
      }
      const std::size_t take =
          std::min<std::size_t>(n, static_cast<std::size_t>(bs) - block.size());
      block.insert(block.end(), src, src + take);
      src += take, n -= take;
      if (block.size() == bs) {
        deflate_block(block.data(), block.size());
        block.clear();
      }
    }
  });
  if (!block.empty()) deflate_block(block.data(), block.size());
  put_word(p.header, nblocks, opt.header, a.name);
  put_word(p.header, bs, opt.header, a.name);
  put_word(p.header, total % bs, opt.header, a.name);
  for (const std::uint64_t s : sizes) put_word(p.header, s, opt.header, a.name);
  return p;
#else
  (void)opt;
  throw InputError("lbdem: VTK array '" + a.name +
                   "': zlib compression was asked for, but lbdem was built without zlib "
                   "(LBDEM_HAVE_ZLIB undefined; Debian: apt-get install zlib1g-dev, then "
                   "reconfigure with -DLBDEM_WITH_ZLIB=ON)");
#endif
}

inline void check_options(const VtkOptions& opt) {
  if (opt.compression == VtkCompression::none) return;
  require(opt.format != VtkFormat::ascii,
          "VTK zlib compression applies to the binary and appended formats, not to ascii");
  require(vtk_zlib_available,
          "VTK zlib compression was asked for, but lbdem was built without zlib "
          "(LBDEM_HAVE_ZLIB undefined; Debian: apt-get install zlib1g-dev, then reconfigure with "
          "-DLBDEM_WITH_ZLIB=ON)");
  require(opt.zlib_level >= 0 && opt.zlib_level <= 9, "VTK zlib level is ", opt.zlib_level,
          ", allowed range [0, 9]");
  require(opt.block_size >= 1 && opt.block_size <= (1ull << 30), "VTK zlib block size is ",
          opt.block_size, " bytes, allowed range [1, 2^30]");
}

/// Writes the DataArray elements of one file and, for the appended format, the <AppendedData>
/// block after the dataset (finish()). The views must stay alive until finish().
class ArrayWriter {
 public:
  explicit ArrayWriter(const VtkOptions& opt) : opt_(opt) { check_options(opt); }

  void data_array(std::ostream& os, const VtkArrayView& a, const char* indent) {
    const char* format = opt_.format == VtkFormat::ascii    ? "ascii"
                         : opt_.format == VtkFormat::binary ? "binary"
                                                            : "appended";
    os << indent << "<DataArray type=\"" << vtk_type_name(a.type) << "\" Name=\""
       << xml_escape(a.name) << "\" NumberOfComponents=\"" << a.components << "\" format=\""
       << format << '"';
    const bool zlib = opt_.compression == VtkCompression::zlib;
    if (opt_.format == VtkFormat::appended) {
      os << " offset=\"" << offset_ << "\"/>\n";
      std::uint64_t size = 0;
      if (zlib) {
        packed_.push_back(zlib_pack(a, opt_));
        size = packed_.back().size();
      } else {
        const std::uint64_t nbytes = byte_count(a);
        std::vector<unsigned char> h;
        put_word(h, nbytes, opt_.header, a.name);  // checks the UInt32 limit now
        size = h.size() + nbytes;
      }
      pending_.push_back(&a);
      offset_ += size;
      return;
    }
    os << ">\n" << indent << "  ";
    if (opt_.format == VtkFormat::ascii) {
      std::string line;
      for (index_t i = 0; i < a.tuples; ++i) {
        for (int c = 0; c < a.components; ++c) {
          a.append_text(i, c, line);
          line += ' ';
        }
        if (line.size() > 100) {  // keep lines short for editors; readers ignore whitespace
          os << line << '\n' << indent << "  ";
          line.clear();
        }
      }
      os << line << '\n';
    } else if (zlib) {  // header and blocks are two base64 streams, as VTK writes them
      const Packed p = zlib_pack(a, opt_);
      Base64Stream head(os);
      head.put(p.header.data(), p.header.size());
      head.finish();
      Base64Stream body(os);
      body.put(p.data.data(), p.data.size());
      body.finish();
      os << '\n';
    } else {
      std::vector<unsigned char> h;
      put_word(h, byte_count(a), opt_.header, a.name);
      Base64Stream b64(os);
      b64.put(h.data(), h.size());
      for_each_chunk(a, [&](const unsigned char* p, std::size_t n) { b64.put(p, n); });
      b64.finish();
      os << '\n';
    }
    os << indent << "</DataArray>\n";
  }

  /// Writes the <AppendedData> block (appended format with at least one array; else nothing).
  void finish(std::ostream& os) {
    if (opt_.format != VtkFormat::appended || pending_.empty()) return;
    os << "  <AppendedData encoding=\"raw\">\n   _";
    for (std::size_t k = 0; k < pending_.size(); ++k) {
      if (opt_.compression == VtkCompression::zlib) {
        const Packed& p = packed_[k];
        write_bytes(os, p.header.data(), p.header.size());
        write_bytes(os, p.data.data(), p.data.size());
      } else {
        const VtkArrayView& a = *pending_[k];
        std::vector<unsigned char> h;
        put_word(h, byte_count(a), opt_.header, a.name);
        write_bytes(os, h.data(), h.size());
        for_each_chunk(a, [&](const unsigned char* p, std::size_t n) { write_bytes(os, p, n); });
      }
    }
    os << "\n  </AppendedData>\n";
    pending_.clear();
    packed_.clear();
    offset_ = 0;
  }

 private:
  static void write_bytes(std::ostream& os, const unsigned char* p, std::size_t n) {
    os.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
  }
  VtkOptions opt_;
  std::uint64_t offset_ = 0;
  std::vector<const VtkArrayView*> pending_;
  std::vector<Packed> packed_;
};

inline void write_header(std::ostream& os, const char* type, const VtkOptions& opt) {
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"" << type << "\" version=\"1.0\" byte_order=\""
     << (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian")
     << "\" header_type=\"" << (opt.header == VtkHeaderType::uint32 ? "UInt32" : "UInt64") << '"';
  if (opt.compression == VtkCompression::zlib && opt.format != VtkFormat::ascii)
    os << " compressor=\"vtkZLibDataCompressor\"";
  os << ">\n";
}

inline std::ofstream open_output(const std::filesystem::path& path) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  require(static_cast<bool>(os), "cannot open '", path.string(), "' for writing");
  return os;
}

inline void close_output(std::ofstream& os, const std::filesystem::path& path) {
  os.close();
  require(static_cast<bool>(os), "failed writing '", path.string(), "'");
}

inline void write_arrays(std::ostream& os, const char* section,
                         const std::vector<VtkArrayView>& arrays, ArrayWriter& w) {
  if (arrays.empty()) return;
  os << "      <" << section;
  // Mark the first scalar and vector so ParaView colours/glyphs by them by default.
  for (const auto& a : arrays) {
    if (a.components == 1) {
      os << " Scalars=\"" << xml_escape(a.name) << '"';
      break;
    }
  }
  for (const auto& a : arrays) {
    if (a.components == 3) {
      os << " Vectors=\"" << xml_escape(a.name) << '"';
      break;
    }
  }
  os << ">\n";
  for (const auto& a : arrays) w.data_array(os, a, "        ");
  os << "      </" << section << ">\n";
}

inline void check_unique(const std::vector<VtkArrayView>& arrays, const std::string& name) {
  require(!name.empty(), "VTK array name is empty");
  for (const auto& a : arrays) require(a.name != name, "VTK array '", name, "' added twice");
}

inline std::string num(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

}  // namespace detail

}  // namespace lbdem::io
