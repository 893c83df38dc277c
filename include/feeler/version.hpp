// feeler version macros; CMake reads project(VERSION) from here, so this is the one source.
#pragma once

#define FEELER_VERSION_MAJOR 0
#define FEELER_VERSION_MINOR 1
#define FEELER_VERSION_PATCH 0
#define FEELER_VERSION_STRING "0.1.0"

namespace feeler {
inline constexpr int version_major = FEELER_VERSION_MAJOR;
inline constexpr int version_minor = FEELER_VERSION_MINOR;
inline constexpr int version_patch = FEELER_VERSION_PATCH;
}  // namespace feeler
