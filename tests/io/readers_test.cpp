// The point-file readers: PCD in all three encodings (against hand-written files and, for the real Kinect
// frames, against the tests' own independent reader), XYZ text, and the errors for bad files.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "feeler/io.hpp"
#include "support/pcd.hpp"

using namespace feeler;

namespace {

struct TempFile {
  std::string path;
  explicit TempFile(const std::string& name)
      : path((std::filesystem::temp_directory_path() / ("feeler_io_" + std::to_string(::getpid()) + "_" + name))
                 .string()) {}
  ~TempFile() { std::filesystem::remove(path); }
  void write(const std::string& bytes) const {
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
};

template <class T>
std::string raw(T v) {
  std::string s(sizeof v, '\0');
  std::memcpy(s.data(), &v, sizeof v);
  return s;
}

// Three points, fields x y z (floats), rgb (u32) and intensity (double): values chosen to be checkable.
const float kX[3] = {0.5f, -1.25f, NAN}, kY[3] = {0.25f, 2.0f, NAN}, kZ[3] = {1.0f, 3.5f, NAN};
const std::string kHeader =
    "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y rgb z intensity\nSIZE 4 4 4 4 8\n"
    "TYPE F F U F F\nCOUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";

void check_points(const io::PcdData& d) {
  REQUIRE(d.points.size() == 3);
  CHECK(d.width == 3);
  CHECK(d.height == 1);
  for (int i = 0; i < 2; ++i) {
    CHECK(d.points[i].x() == kX[i]);
    CHECK(d.points[i].y() == kY[i]);
    CHECK(d.points[i].z() == kZ[i]);
  }
  CHECK(std::isnan(d.points[2].x()));
  CHECK(std::isnan(d.points[2].z()));
}

}  // namespace

TEST_CASE("PCD ascii, binary and binary_compressed files read the same points") {
  TempFile f("fields.pcd");
  SUBCASE("ascii") {
    f.write(kHeader + "DATA ascii\n0.5 0.25 255 1 7.5\n\n-1.25 2 0 3.5 8\nnan nan 1 nan 0\n");
    check_points(io::read_pcd(f.path));
  }
  SUBCASE("binary") {
    std::string data;
    for (int i = 0; i < 3; ++i) data += raw(kX[i]) + raw(kY[i]) + raw(std::uint32_t{255}) + raw(kZ[i]) + raw(7.5);
    f.write(kHeader + "DATA binary\n" + data);
    check_points(io::read_pcd(f.path));
  }
  SUBCASE("binary_compressed: one array per field, LZF literal runs") {
    std::string soa;
    for (int i = 0; i < 3; ++i) soa += raw(kX[i]);
    for (int i = 0; i < 3; ++i) soa += raw(kY[i]);
    for (int i = 0; i < 3; ++i) soa += raw(std::uint32_t{255});
    for (int i = 0; i < 3; ++i) soa += raw(kZ[i]);
    for (int i = 0; i < 3; ++i) soa += raw(7.5);
    std::string lzf;  // literal runs of at most 32 bytes: control byte len - 1, then the bytes
    for (std::size_t at = 0; at < soa.size(); at += 32) {
      const std::size_t n = std::min<std::size_t>(32, soa.size() - at);
      lzf += static_cast<char>(n - 1);
      lzf += soa.substr(at, n);
    }
    f.write(kHeader + "DATA binary_compressed\n" + raw(std::uint32_t(lzf.size())) + raw(std::uint32_t(soa.size())) +
            lzf);
    check_points(io::read_pcd(f.path));
    // The same stream with a back reference: 8 bytes copied from 8 back (x of point 0 and 1 repeated).
    std::string ref_stream;
    ref_stream += static_cast<char>(7);
    ref_stream += soa.substr(0, 8);
    ref_stream += static_cast<char>((6 << 5) | 0);  // length 6 + 2 = 8, offset high bits 0
    ref_stream += static_cast<char>(7);             // offset low byte: 7 + 1 = 8
    std::vector<unsigned char> out;
    const auto* in = reinterpret_cast<const unsigned char*>(ref_stream.data());
    REQUIRE_FALSE(io::detail::lzf_decompress(in, ref_stream.size(), 16, out).has_value());
    CHECK(std::memcmp(out.data(), soa.data(), 8) == 0);
    CHECK(std::memcmp(out.data() + 8, soa.data(), 8) == 0);
  }
}

TEST_CASE("the real Kinect frames decode as the tests' own reader decodes them: width x height, NaNs kept") {
  for (const char* name : {"kinect_milk_cartoon.pcd", "kinect_grabber_frame.pcd"}) {
    const std::string path = std::string(FEELER_SHARED_DIR) + "/data/rgbd/" + name;
    if (!std::filesystem::exists(path)) {
      MESSAGE("skipped: " << path << " not found");
      continue;
    }
    CAPTURE(name);
    const io::PcdData d = io::read_pcd(path);
    const test::PcdCloud ref = test::read_pcd(path);
    CHECK(d.width == 640);
    CHECK(d.height == 480);
    REQUIRE(d.points.size() == ref.points.size());
    std::size_t nan = 0, differ = 0;
    for (std::size_t i = 0; i < d.points.size(); ++i) {
      const float want[3] = {ref.points[i].x, ref.points[i].y, ref.points[i].z};
      differ += std::memcmp(d.points[i].data(), want, sizeof want) != 0;  // bit for bit, NaN payloads too
      nan += std::isnan(d.points[i].x());
    }
    CHECK(differ == 0);
    CHECK(nan > d.points.size() / 20);  // the data's README: about 21% and 12%
    CHECK(nan < d.points.size() / 3);
  }
}

TEST_CASE("bad PCD files are errors naming the file and where") {
  TempFile f("bad.pcd");
  const auto error = [&](const std::string& bytes) -> io::ReadError {
    f.write(bytes);
    try {
      io::read_pcd(f.path);
    } catch (const io::ReadError& e) {
      CHECK(std::string(e.what()).find(f.path) != std::string::npos);
      return e;
    }
    FAIL("read a bad file: " << bytes.substr(0, 60));
    return io::ReadError("", "");
  };
  CHECK(std::string(
            error("VERSION 0.7\nFIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n").what())
            .find("no x, y and z") != std::string::npos);
  CHECK(error(kHeader).what() != std::string());                                   // no DATA line
  CHECK(std::string(error("").what()).find("no DATA line") != std::string::npos);  // an empty file
  const io::ReadError short_ascii = error(kHeader + "DATA ascii\n0.5 0.25 255 1 7.5\n-1.25 2 0\n");
  CHECK(short_ascii.line() == 13);
  CHECK(error(kHeader + "DATA binary\n" + std::string(30, '\0')).offset().has_value());
  CHECK(
      error(kHeader + "DATA binary_compressed\n" + raw(std::uint32_t(4)) + raw(std::uint32_t(72)) + "\x1f\x01\x02\x03")
          .offset()
          .has_value());
  error("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n");  // 2 x 2 != 3
  error("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");                 // SIZE short
  error("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");               // a 2-byte z
  error(kHeader + "DATA lzma\n");
  // A header claiming 65 million points over a few bytes of data is refused, and before anything that size is
  // allocated: the fuzzer's finding (7.8 GB for a 200-byte file) is in its corpus, where the allocation limit
  // catches it; here, the errors.
  const std::string huge = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4\nHEIGHT 16254363\n";
  CHECK(error(huge + "DATA binary\n" + std::string(24, '\xff')).offset().has_value());
  CHECK(std::string(error(huge + "DATA binary_compressed\n" + raw(std::uint32_t(4)) +
                          raw(std::uint32_t(4 * 16254363 * 12)) + "\x1f\x01\x02\x03")
                        .what())
            .find("do not fit") != std::string::npos);
  // 2^31 points of exactly 2^33 bytes: their product wraps to 0, which an empty compressed block matched,
  // and 24 GB were asked for. Refused.
  std::string fields = "FIELDS x y z p", sizes = "SIZE 4 4 4 4", types = "TYPE F F F F", counts = "COUNT 1 1 1 1";
  for (int i = 0; i < 16384; ++i) {  // 16,383 x 524,288 + 524,272 bytes: 2^33 with x, y, z and p
    fields += " f" + std::to_string(i), sizes += " 8", types += " F";
    counts += i < 16383 ? " 65536" : " 65534";
  }
  CHECK(
      std::string(error(fields + "\n" + sizes + "\n" + types + "\n" + counts +
                        "\nWIDTH 2147483648\nDATA binary_compressed\n" + raw(std::uint32_t(0)) + raw(std::uint32_t(0)))
                      .what())
          .find("do not fit in memory") != std::string::npos);
  CHECK(
      std::string(
          error("FIELDS x y z w\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 60000\nWIDTH 1\nDATA ascii\n1 2 3 4\n").what())
          .find("cannot hold one point") != std::string::npos);
  CHECK(std::string(error(huge + "DATA ascii\n1 2 3\n").what()).find("ends after 1 of") != std::string::npos);
  CHECK_THROWS_AS(io::read_pcd("/nonexistent/file.pcd"), io::ReadError);
}

TEST_CASE("XYZ text files: comments, blank lines and extra columns are fine, a bad line is named") {
  TempFile f("points.xyz");
  f.write("# x y z intensity\n0.5 0.25 1.0 12\n\n  -1 2 3.5\n1e-3\t2e-3\t3e-3 0 0\nnan 0 1\n");
  const Cloud<float> c = io::read_xyz(f.path);
  REQUIRE(c.size() == 4);
  CHECK(c[0] == Point3<float>(0.5f, 0.25f, 1.0f));
  CHECK(c[1] == Point3<float>(-1, 2, 3.5f));
  CHECK(c[2].z() == 3e-3f);
  CHECK(std::isnan(c[3].x()));
  CHECK(io::read_points(f.path).size() == 4);
  f.write("0 0 0\n1 2\n");
  try {
    io::read_xyz(f.path);
    FAIL("read a line of two numbers");
  } catch (const io::ReadError& e) {
    CHECK(e.line() == 2);
  }
  CHECK_THROWS_AS(io::read_points("segment.ply"), io::ReadError);
  // An empty file: no points (a segment with nothing in it), not an error.
  f.write("");
  CHECK(io::read_xyz(f.path).empty());
  // A value beyond float's range is an infinite coordinate, which the cloud front end drops like NaN.
  f.write("1e39 0 1\n");
  REQUIRE(io::read_xyz(f.path).size() == 1);
  CHECK(std::isinf(io::read_xyz(f.path)[0].x()));
}

TEST_CASE("a directory named like a point file, and a 20 MB bad line, get short ReadErrors") {
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("feeler_io_dir_" + std::to_string(::getpid()))).string();
  for (const char* ext : {".pcd", ".xyz"}) {
    CAPTURE(ext);
    std::filesystem::create_directory(dir + ext);
    try {
      io::read_points(dir + ext);
      FAIL("read a directory");
    } catch (const io::ReadError& e) {  // not std::ios_base::failure
      CHECK(std::string(e.what()).find("directory") != std::string::npos);
    }
    std::filesystem::remove(dir + ext);
  }
  TempFile f("long.xyz");
  f.write(std::string(20'000'000, 'x') + "\n");
  try {
    io::read_xyz(f.path);
    FAIL("read a line of no numbers");
  } catch (const io::ReadError& e) {
    CHECK(e.line() == 1);
    CHECK(std::string(e.what()).size() < 300);  // the line is cut, its length said
    CHECK(std::string(e.what()).find("20000000 bytes") != std::string::npos);
  }
}
