// feeler version macros; CMake reads project(VERSION) from here, so this is the one source.
#pragma once

#define FEELER_VERSION_MAJOR 0
#define FEELER_VERSION_MINOR 1
#define FEELER_VERSION_PATCH 0
#define FEELER_VERSION_STRING "0.1.0"

namespace feeler {
inline constexpr int kVersionMajor = FEELER_VERSION_MAJOR;
inline constexpr int kVersionMinor = FEELER_VERSION_MINOR;
inline constexpr int kVersionPatch = FEELER_VERSION_PATCH;
}  // namespace feeler
