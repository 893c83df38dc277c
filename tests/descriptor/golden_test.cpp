// The paper's descriptor does not change by a bit: LineHistogram and DynamicLineHistogram outputs on seeded
// clouds against a checksum recorded from feeler 0.x (commit d27f793) before the Descriptor concept existed.
// LocalGeometry's against one recorded at a65497c, before its clouds were built as tasks.
#include <doctest/doctest.h>

#include <cstring>
#include <feeler/core/random.hpp>
#include <feeler/descriptor.hpp>
#include <feeler/descriptor/local_geometry.hpp>
#include <feeler/memory/detail/crc32.hpp>
#include <limits>
#include <vector>
#include "support/draws.hpp"

using namespace feeler;

namespace {
// A Gaussian blob per seed: 50-3,050 points, random extents, 2% with a NaN x.
Cloud<float> seeded_cloud(std::uint64_t seed) {
  SplitMix64 g(seed);
  Cloud<float> c;
  const std::size_t n = 50 + g.below(3000);
  const float sx = 0.05f + g.uniformf(), sy = 0.05f + g.uniformf(), sz = 0.05f + g.uniformf();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d n = test::normal3(g);
    Point3<float> p(sx * float(n.x()), sy * float(n.y()) - 0.2f, 0.7f + sz * float(n.z()));
    if (g.chance(0.02)) p.x() = std::numeric_limits<float>::quiet_NaN();
    c.push_back(p);
  }
  return c;
}
}  // namespace

TEST_CASE("the line histogram's output is the one recorded before the Descriptor concept") {
  LineHistogram<16, 14> paper;
  DynamicLineHistogram<> other({.columns = 9, .lines = 5});
  LineHistogram<16, 14, FixedWindow> fixed;
  std::vector<unsigned char> bytes;
  auto put = [&](std::span<const float> d) {
    for (float v : d) {
      unsigned char b[4];
      std::memcpy(b, &v, 4);
      bytes.insert(bytes.end(), b, b + 4);
    }
  };
  for (std::uint64_t s = 1; s <= 40; ++s) {
    const auto c = seeded_cloud(s);
    put(paper.compute(c).values());
    put(other.compute(c).values());
    put(fixed.compute(c).values());
    // The Descriptor interface gives the same values as compute().
    const std::vector<float> via = describe(paper, c);
    const auto direct = paper.compute(c);
    REQUIRE(std::equal(via.begin(), via.end(), direct.descriptor.begin(), direct.descriptor.end()));
  }
  CHECK(bytes.size() == 21120);
  CHECK(detail::crc32(bytes.data(), bytes.size()) == 0xd40729b7u);
}

TEST_CASE("the local-geometry descriptor's output is the one recorded at a65497c, for three settings") {
  // The default; leaf_fraction 1/4, where no radius's queries are the height profile's voxels; three radii,
  // one repeated. Recorded with g++ -O2 and -O0 and clang++ -O1 alike.
  LocalGeometry::Settings quarter;
  quarter.leaf_fraction = 0.25f;
  LocalGeometry::Settings three;
  three.radii_m = {0.3f, 0.1f, 0.1f};
  std::vector<unsigned char> bytes;
  for (const auto& settings : {LocalGeometry::Settings{}, quarter, three}) {
    const LocalGeometry d(settings);
    for (std::uint64_t s = 1; s <= 12; ++s) {
      for (float v : d.compute(seeded_cloud(s)).values) {
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        bytes.insert(bytes.end(), b, b + 4);
      }
    }
  }
  CHECK(bytes.size() == 10224);
  CHECK(detail::crc32(bytes.data(), bytes.size()) == 0x915e3149u);
}

TEST_CASE("the line histogram states its layout") {
  const LineHistogram<16, 14> paper;
  const DescriptorLayout& l = paper.layout();
  CHECK(l.name == "line_histogram");
  CHECK(l.dimension == 56);
  REQUIRE(l.blocks.size() == 4);
  CHECK(l.blocks[2].name == "P");
  CHECK(l.blocks[2].offset == 28);
  CHECK(l.id() ==
        "line_histogram/v1:16x14:bounding_box[56]{N=0+14*0.25~0.100000001,W=14+14*0.25~0.100000001,"
        "P=28+14*0.25~0.100000001,rho=42+14*0.25~0.100000001}");
  CHECK(LineHistogram<16, 14, FixedWindow>().layout().id() != l.id());
  CHECK(DynamicLineHistogram<>({.columns = 16, .lines = 14}).layout().id() == l.id());
}
