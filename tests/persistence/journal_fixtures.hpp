// Shared fixtures for the journal tests: a private temporary directory, deterministic descriptors, and reads of
// the files independent of the library.
#pragma once

#include <stdlib.h>

#include <cstdint>
#include <cstring>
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

/// CRC-32 (IEEE), written here so that hand-made journals do not depend on the library's encoder.
inline std::uint32_t crc32_of(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return ~c;
}

/// Journal bytes made by hand, after docs/journal.md's layout (not the library's encoder): a header of any
/// version and dimension, and frames with any field, CRCs made right.
struct JournalBytes {
  std::vector<unsigned char> bytes;

  void u8(unsigned v) { bytes.push_back(static_cast<unsigned char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8((v >> (8 * i)) & 0xFFu);
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<unsigned>((v >> (8 * i)) & 0xFFu));
  }
  template <class T>
  void raw(T v) {
    unsigned char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    bytes.insert(bytes.end(), b, b + sizeof v);
  }
  void text32(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  void text8(const std::string& s) {
    u8(static_cast<unsigned>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
  }

  /// magic, version, length, dimension, six texts, CRC.
  static JournalBytes header(std::uint32_t version, std::uint32_t dimension, const std::vector<std::string>& texts) {
    JournalBytes j;
    for (char c : std::string("FEELERMJ")) j.u8(static_cast<unsigned char>(c));
    j.u32(version), j.u32(0), j.u32(dimension);
    for (const std::string& t : texts) j.text32(t);
    const auto length = static_cast<std::uint32_t>(j.bytes.size() + 4);
    for (int i = 0; i < 4; ++i)
      j.bytes[12 + static_cast<std::size_t>(i)] = static_cast<unsigned char>(length >> (8 * i));
    j.u32(crc32_of(j.bytes.data(), j.bytes.size()));
    return j;
  }

  /// A frame around `payload`: length, its CRC, payload, its CRC.
  void frame(const std::vector<unsigned char>& payload) {
    const std::size_t at = bytes.size();
    u32(static_cast<std::uint32_t>(payload.size()));
    u32(crc32_of(bytes.data() + at, 4));
    bytes.insert(bytes.end(), payload.begin(), payload.end());
    u32(crc32_of(payload.data(), payload.size()));
  }

  /// The payload of a record event (kinds 1 to 4).
  struct Record {
    unsigned kind = 1, label = 1, source = 0;
    std::uint32_t relabels = 0;
    std::uint64_t id = 1, origin_id = 1;
    double timestamp_s = 0;
    std::int64_t wall_ns = 1;
    std::uint32_t counter = 0;
    std::string origin = "local", clock_origin = "local";
    std::vector<float> values{};
  };
  static std::vector<unsigned char> payload(const Record& r) {
    JournalBytes p;
    p.u8(r.kind), p.u8(r.label), p.u8(r.source), p.u8(0), p.u32(r.relabels), p.u64(r.id), p.u64(r.origin_id);
    p.raw(r.timestamp_s), p.u64(static_cast<std::uint64_t>(r.wall_ns)), p.u32(r.counter);
    p.text8(r.origin), p.text8(r.clock_origin);
    for (float v : r.values) p.raw(v);
    return p.bytes;
  }
  void record(const Record& r) { frame(payload(r)); }
};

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
