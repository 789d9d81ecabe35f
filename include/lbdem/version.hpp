#pragma once
// lbdem version: the single source of truth, read by CMake at configure time.
#define LBDEM_VERSION_MAJOR 0
#define LBDEM_VERSION_MINOR 1
#define LBDEM_VERSION_PATCH 0

namespace lbdem {
inline constexpr int version_major = LBDEM_VERSION_MAJOR;
inline constexpr int version_minor = LBDEM_VERSION_MINOR;
inline constexpr int version_patch = LBDEM_VERSION_PATCH;
}  // namespace lbdem
