// Fuzz target: the point-file readers (PCD ascii / binary / binary_compressed with its LZF, and XYZ). The first
// byte picks the suffix; the rest is the file. Anything either loads to finite-or-NaN points or is a ReadError.
#include <feeler/io/points.hpp>

#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string& path = feeler::fuzz::scratch(data[0] % 2 ? "cloud.xyz" : "cloud.pcd");
  feeler::fuzz::write_file(path, data + 1, size - 1);
  try {
    const feeler::Cloud<float> cloud = feeler::io::read_points(path);
    volatile float sink = 0;
    for (const auto& p : cloud) sink = sink + p.x();  // every point is readable memory
  } catch (const feeler::io::ReadError&) {
  }
  return 0;
}
