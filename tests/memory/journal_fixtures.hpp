// Shared fixtures for the journal tests: a private temporary directory and deterministic descriptors.
#pragma once

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "memory/helpers.hpp"

namespace feeler::test {

struct TempDir {
  std::string path;
  TempDir() : TempDir(std::filesystem::temp_directory_path()) {}
  explicit TempDir(const std::filesystem::path& base) {
    std::string tmpl = (base / "feeler_memory_XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  /// In memory where the system has a tmpfs: for tests about the page cache (a killed process), not the disk.
  static TempDir in_memory() { return std::filesystem::is_directory("/dev/shm") ? TempDir("/dev/shm") : TempDir(); }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return path + "/" + name; }
};

/// The descriptor of record `id`, so a reader can check any record without the writer's help.
inline std::vector<float> descriptor_for(std::uint64_t id, std::size_t dim) {
  SplitMix g{id * 7919 + 1};
  return random_descriptor(g, dim);
}

inline std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}
inline void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace feeler::test
