// Shared fixtures for the journal tests: a private temporary directory, deterministic descriptors, and reads of
// the files independent of the library.
#pragma once

#include <stdlib.h>

#include <cstdint>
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

/// A little-endian u32 (the journal's integers), read independently of the library.
inline std::uint32_t get_u32(const unsigned char* p) {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

/// The temporary files a replacement of `journal` left beside it (`<journal>.tmp*`): none, once it finished.
inline std::vector<std::string> temporaries_beside(const std::string& journal) {
  const std::filesystem::path p(journal);
  const std::string prefix = p.filename().string() + ".tmp";
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path().string());
  return out;
}

}  // namespace feeler::test
