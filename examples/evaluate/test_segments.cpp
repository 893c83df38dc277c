// The segment list parser of feeler_evaluate: header, quotes, relative paths, errors with their line.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "segments.hpp"

namespace {
std::string write(const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("feeler_seg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "list.csv").string();
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("a segment list: columns by header, quoted fields, paths relative to the list") {
  const std::string path =
      write("group,path,label,source\n\"bush, big\",a.xyz,traversable,kinect\n\nw,/abs/b.pcd,not_traversable,x\n");
  const auto list = feeler_examples::read_segment_list(path);
  REQUIRE(list.segments.size() == 2);
  CHECK(list.has_groups);
  CHECK(list.segments[0].group == "bush, big");
  CHECK(list.segments[0].path == (std::filesystem::path(path).parent_path() / "a.xyz").string());
  CHECK(list.segments[0].label == feeler::Label::Traversable);
  CHECK(list.segments[1].path == "/abs/b.pcd");
  CHECK(list.segments[1].line == 4);
  CHECK_FALSE(feeler_examples::read_segment_list(write("path,label\na.xyz,traversable\n")).has_groups);
}

TEST_CASE("bad segment lists name the line") {
  const auto fails_at = [](const std::string& text, const std::string& line) {
    try {
      feeler_examples::read_segment_list(write(text));
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()).find(line) != std::string::npos);
      return;
    }
    FAIL("accepted: " << text);
  };
  fails_at("file,label\na,traversable\n", "line 1");
  fails_at("path,label\na.xyz,yes\n", "line 2");
  fails_at("path,label\na.xyz\n", "line 2");
  fails_at("path,label,group\na.xyz,traversable,\n", "line 2");
  fails_at("path,label\n\"a.xyz,traversable\n", "line 2");
  fails_at("path,label\n", "no segments");
}

TEST_CASE("environments: their own column, else the group") {
  const auto with = feeler_examples::read_segment_list(
      write("path,label,group,environment\na.xyz,traversable,g1,orchard\nb.xyz,not_traversable,g2,road\n"));
  CHECK(with.has_environments);
  CHECK(with.segments[0].environment == "orchard");
  CHECK(with.segments[1].environment == "road");
  const auto groups = feeler_examples::read_segment_list(write("path,label,group\na.xyz,traversable,g1\n"));
  CHECK_FALSE(groups.has_environments);
  CHECK(groups.segments[0].environment == "g1");
  CHECK(feeler_examples::read_segment_list(write("path,label\na.xyz,traversable\n")).segments[0].environment.empty());
  CHECK_THROWS_WITH_AS(feeler_examples::read_segment_list(write("path,label,environment\na.xyz,traversable,\n")),
                       doctest::Contains("line 2"), std::runtime_error);
}
