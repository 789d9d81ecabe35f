#pragma once
// Shared by the reader fuzz harnesses: the input as a file (for readers that take a path), and
// the one outcome a bad input may have besides success, an InputError with a message. Anything
// else (a crash, a sanitizer report, another exception, a broken property) ends the run.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "lbdem/core/error.hpp"

namespace lbdem_fuzz {

/// A file of this process's own, in the temporary directory, holding `bytes`.
inline std::filesystem::path as_file(std::string_view bytes, const char* name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("lbdem-fuzz-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  os.close();
  if (!os) std::abort();
  return path;
}

/// Runs `read`; an InputError must say something, any other exception escapes (and ends the run).
template <class F>
void accept_input_errors(F&& read) {
  try {
    read();
  } catch (const lbdem::InputError& e) {
    if (std::string_view(e.what()).empty()) std::abort();
  }
}

/// Aborts with a message when a property of a successful read does not hold.
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "lbdem fuzz: property failed: %s\n", what);
    std::abort();
  }
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace lbdem_fuzz
