// LZF decompression (liblzf's format, which PCL's binary_compressed PCD files use). Written here because
// no dependency the core may use ships it; every read is bounds-checked.
#pragma once

#include <cstddef>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

namespace feeler::io::detail {

/// The `out_size` bytes that `in` decompresses to, or the reason it cannot.
inline std::optional<std::string> lzf_decompress(const unsigned char* in, std::size_t in_size, std::size_t out_size,
                                                 std::vector<unsigned char>& out) {
  out.assign(out_size, 0);
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      const std::size_t len = ctrl + 1;
      if (len > in_size - ip || len > out_size - op) return "LZF literal runs past the data";
      std::memcpy(out.data() + op, in + ip, len);
      ip += len;
      op += len;
    } else {  // a back reference: length (ctrl >> 5) + 2 (7: plus the next byte), offset from the low bits + 1
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) return "LZF length truncated";
        len += in[ip++];
      }
      len += 2;
      if (ip >= in_size) return "LZF offset truncated";
      const std::size_t back = ((ctrl & 31u) << 8) + in[ip++] + 1;
      if (back > op || len > out_size - op) return "LZF reference out of range";
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap: byte by byte
    }
  }
  if (op != out_size)
    return "LZF data decompresses to " + std::to_string(op) + " bytes, the header says " + std::to_string(out_size);
  return std::nullopt;
}

}  // namespace feeler::io::detail
