// feeler_sim_segments: writes a labelled segment set from the simulator in feeler_evaluate's input format,
// to try the tool (and to test it): Kinect views as .pcd, spinning-LiDAR views as .xyz, one group per object.
// With --like-real, LiDAR segments cut and placed as the real development segments are, from three simulated
// sites that mirror that set's (sim_sites.hpp), with an environment column: the simulator as its proxy.
//
//   feeler_sim_segments --out DIR [--instances N] [--seed S] [--like-real]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../common/labelled_views.hpp"
#include "sim_sites.hpp"

using namespace feeler_examples;

namespace {
// The tool's frame: the camera's, ground at y = +0.3 m (the views are in the ground frame, ground y = 0).
feeler::Point3<float> to_tool_frame(feeler::Point3<float> p) { return p + feeler::Point3<float>(0, 0.3f, 0); }

void write_pcd(const std::string& path, const feeler::Cloud<float>& points) {
  std::ofstream f(path);
  f << "# .PCD v0.7 - written by feeler_sim_segments\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    << "WIDTH " << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA ascii\n";
  char line[96];
  for (const auto& p : points) {
    const auto q = to_tool_frame(p);
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", double(q.x()), double(q.y()), double(q.z()));
    f << line;
  }
}
void write_xyz(const std::string& path, const feeler::Cloud<float>& points) {
  std::ofstream f(path);
  f << "# x y z (m), camera frame, ground at y = 0.3 m\n";
  char line[96];
  for (const auto& p : points) {
    const auto q = to_tool_frame(p);
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", double(q.x()), double(q.y()), double(q.z()));
    f << line;
  }
}
// The three simulated sites, each kind's count of segments (times `instances`): a view at a range drawn in
// its label's interval, cut like the real set; a view whose cut keeps too little is drawn again (at most 20).
std::size_t write_like_real(const std::string& out, std::uint64_t instances, std::uint64_t seed) {
  std::ofstream csv(out + "/segments.csv");
  csv << "path,label,group,environment\n";
  std::size_t written = 0;
  for (const SimSite& site : sim_sites())
    for (const auto& [kind, count] : site.kinds)
      for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(count) * instances; ++i) {
        const bool traversable = feeler::sim::is_traversable(kind);
        const feeler::sim::LidarViewSettings vs = view_settings(site, kind);
        const std::uint64_t instance = seed * 100003 + i;
        feeler::Cloud<float> cut;
        for (std::uint64_t attempt = 0; attempt < 20 && cut.empty(); ++attempt) {
          const auto v = feeler::sim::lidar_view(kind, instance, attempt, site.lidar, vs);
          cut = cut_like_real(v.segment, instance * 31 + attempt);
        }
        if (cut.empty()) continue;
        std::string name = site.name + "_" + feeler::sim::to_string(kind);
        for (char& c : name)
          if (c == ' ' || c == ':' || c == '(' || c == ')' || c == ',') c = '_';
        name.append("_").append(std::to_string(i));
        std::ofstream f(out + "/" + name + ".xyz");
        char line[96];
        for (const auto& p : cut) {
          std::snprintf(line, sizeof line, "%.4f %.4f %.4f\n", double(p.x()), double(p.y()), double(p.z()));
          f << line;
        }
        csv << name << ".xyz," << (traversable ? "traversable" : "not_traversable") << "," << name << "," << site.name
            << "\n";
        ++written;
      }
  return written;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out;
  std::uint64_t instances = 4, seed = 1;
  bool like_real = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--instances" && i + 1 < argc)
      instances = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--seed" && i + 1 < argc)
      seed = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--like-real")
      like_real = true;
    else
      return std::fprintf(stderr, "usage: feeler_sim_segments --out DIR [--instances N] [--seed S] [--like-real]\n"), 2;
  }
  if (out.empty() || instances == 0 || instances > 1000)
    return std::fprintf(stderr,
                        "usage: feeler_sim_segments --out DIR [--instances N (1-1000)] [--seed S] [--like-real]\n"),
           2;
  std::filesystem::create_directories(out);
  if (like_real) {
    const std::size_t n = write_like_real(out, instances, seed);
    std::printf("wrote %zu segments like the real development set and %s/segments.csv\n", n, out.c_str());
    return 0;
  }
  std::ofstream csv(out + "/segments.csv");
  csv << "path,label,group,source\n";
  std::size_t written = 0;
  for (const auto kind : study_kinds())
    for (std::uint64_t i = 0; i < instances; ++i) {
      const std::uint64_t instance = seed * 100003 + i;
      std::string group = feeler::sim::to_string(kind);
      for (char& c : group)
        if (c == ' ' || c == ':' || c == '(' || c == ')' || c == ',') c = '_';
      group.append("-").append(std::to_string(i));  // (not "-" + to_string: GCC 12 -Wrestrict misfires)
      const View views[2] = {kinect_sample(kind, instance, 0, KinectVariant::Clean),
                             lidar_sample(kind, instance, 1, feeler::sim::LidarSettings::vlp16())};
      for (int s = 0; s < 2; ++s) {
        if (views[s].points.size() < 20) continue;  // as labelled data sets keep segments of 20 points or more
        const std::string file = group + (s == 0 ? "-kinect.pcd" : "-vlp16.xyz");
        (s == 0 ? write_pcd : write_xyz)(out + "/" + file, views[s].points);
        csv << file << "," << (views[s].label == feeler::Label::Traversable ? "traversable" : "not_traversable") << ","
            << group << "," << (s == 0 ? "kinect" : "vlp16") << "\n";
        ++written;
      }
    }
  std::printf("wrote %zu segments and %s/segments.csv\n", written, out.c_str());
  return 0;
}
