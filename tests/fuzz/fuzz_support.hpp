// What the fuzz targets share: a private scratch file per process, and the exceptions that count as a clear
// refusal (anything else escaping, a crash, a hang or a sanitizer report is a finding).
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace feeler::fuzz {

/// A file path in a directory made once per process (tmpfs when there is one, so each input costs little).
inline const std::string& scratch(const char* name) {
  static const std::string dir = [] {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    std::string tmpl = (base / "feeler_fuzz_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) std::abort();
    return tmpl;
  }();
  static std::string path;
  path = dir + "/" + name;
  return path;
}

inline void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

}  // namespace feeler::fuzz
