// A minimal reader of PCL's .pcd files for tests (binary and binary_compressed, i.e. LZF), for
// the x y z [rgba] float clouds in ../shared/data/rgbd. Written here so the tests need no PCL.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace feeler::test {

/// PCL's PointXYZRGBA layout minus padding: 16 bytes, xyz at offset 0.
struct PcdPoint {
  float x, y, z;
  std::uint32_t rgba;
};

struct PcdCloud {
  std::size_t width = 0, height = 0;
  std::vector<PcdPoint> points;
};

/// LZF decompression (liblzf's format, as PCL writes it); throws on a corrupt stream.
inline std::vector<unsigned char> lzf_decompress(const unsigned char* in, std::size_t in_size, std::size_t out_size) {
  std::vector<unsigned char> out(out_size);
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (ip + len > in_size || op + len > out_size) throw std::runtime_error("lzf: literal overruns");
      std::memcpy(out.data() + op, in + ip, len);
      ip += len;
      op += len;
    } else {  // back reference: length (ctrl >> 5) + 2, offset ((ctrl & 31) << 8) + next byte + 1
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) throw std::runtime_error("lzf: truncated length");
        len += in[ip++];
      }
      len += 2;
      if (ip >= in_size) throw std::runtime_error("lzf: truncated offset");
      const std::size_t back = ((ctrl & 31u) << 8) + in[ip++] + 1;
      if (back > op || op + len > out_size) throw std::runtime_error("lzf: reference out of range");
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap: byte by byte
    }
  }
  if (op != out_size) throw std::runtime_error("lzf: decompressed size mismatch");
  return out;
}

/// Reads a .pcd with FIELDS x y z rgba (or x y z), all 4-byte, COUNT 1.
inline PcdCloud read_pcd(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error("pcd: cannot open " + path);
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::size_t pos = 0, points = 0, fields = 0;
  PcdCloud cloud;
  std::string data;
  while (data.empty()) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) throw std::runtime_error("pcd: header without DATA");
    std::istringstream line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    line >> key;
    if (key == "FIELDS") {
      std::string f;
      std::vector<std::string> names;
      while (line >> f) names.push_back(f);
      fields = names.size();
      if (fields < 3 || names[0] != "x" || names[1] != "y" || names[2] != "z" || fields > 4)
        throw std::runtime_error("pcd: expected fields x y z [rgba]");
    } else if (key == "SIZE") {
      for (int s; line >> s;)
        if (s != 4) throw std::runtime_error("pcd: expected 4-byte fields");
    } else if (key == "WIDTH") {
      line >> cloud.width;
    } else if (key == "HEIGHT") {
      line >> cloud.height;
    } else if (key == "POINTS") {
      line >> points;
    } else if (key == "DATA") {
      line >> data;
    }
  }
  cloud.points.assign(points, PcdPoint{0, 0, 0, 0});
  auto set_field = [&](std::size_t point, std::size_t field, const unsigned char* src) {
    auto* dst = reinterpret_cast<unsigned char*>(&cloud.points[point]) + 4 * field;
    std::memcpy(dst, src, 4);
  };
  const auto* raw = reinterpret_cast<const unsigned char*>(bytes.data()) + pos;
  const std::size_t raw_size = bytes.size() - pos;
  if (data == "binary") {  // interleaved records
    if (raw_size < points * fields * 4) throw std::runtime_error("pcd: binary data truncated");
    for (std::size_t i = 0; i < points; ++i)
      for (std::size_t f = 0; f < fields; ++f) set_field(i, f, raw + (i * fields + f) * 4);
  } else if (data == "binary_compressed") {  // u32 compressed size, u32 size, LZF of one array per field
    std::uint32_t sizes[2];
    if (raw_size < sizeof sizes) throw std::runtime_error("pcd: compressed header truncated");
    std::memcpy(sizes, raw, sizeof sizes);
    if (sizes[0] > raw_size - sizeof sizes || sizes[1] != points * fields * 4)
      throw std::runtime_error("pcd: compressed sizes inconsistent");
    const auto soa = lzf_decompress(raw + sizeof sizes, sizes[0], sizes[1]);
    for (std::size_t f = 0; f < fields; ++f)
      for (std::size_t i = 0; i < points; ++i) set_field(i, f, soa.data() + (f * points + i) * 4);
  } else {
    throw std::runtime_error("pcd: unknown DATA " + data);
  }
  return cloud;
}

}  // namespace feeler::test
