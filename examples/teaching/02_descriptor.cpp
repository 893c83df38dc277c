// Lesson 02: the line-histogram descriptor of paper II.C, on an object you can draw by hand.
// Look at: the 16 x 14 grid of point counts, then how each line (row) becomes four numbers
// N (clusters), W (widest cluster), P (points in the fullest cluster) and rho (line density).
#include <cstdio>

#include <feeler/descriptor.hpp>

#include "lesson.hpp"

int main() {
  std::printf("Lesson 02: the line-histogram descriptor\n\n");

  // An arch, as the camera sees it (x right, y down, 1 cm point spacing): a top bar over two legs.
  // Depth (z) does not matter: the descriptor projects the object on the image plane.
  feeler::Cloud<float> arch;
  for (int ix = 0; ix <= 60; ++ix) {
    for (int iy = 0; iy <= 70; ++iy) {
      const bool bar = iy <= 12, leg = ix <= 12 || ix >= 48;
      if (bar || leg) arch.push_back({0.01f * float(ix), 0.01f * float(iy), 1.0f});
    }
  }

  // The paper's grid follows the object's bounding box, so the descriptor describes shape, not
  // where the object is or how big it is.
  const feeler::LineHistogram<> histogram;
  const auto r = histogram.compute(arch);
  std::printf("%zu points, %zu used; window x [%.2f, %.2f] m, y [%.2f, %.2f] m\n\n", r.counts.input, r.counts.used,
              r.window.x_min_m, r.window.x_max_m, r.window.y_min_m, r.window.y_max_m);

  // The raw grid: one row per line, top line first; '.' is an empty bin.
  const feeler::BinGridView grid = r.grid();
  std::printf("line | points per bin (16 columns, left to right)        | N  W   P   points\n");
  for (std::size_t l = 0; l < grid.lines(); ++l) {
    std::printf("%4zu | ", l);
    for (const std::uint32_t count : grid.line(l)) count ? std::printf("%3u", count) : std::printf("  .");
    const feeler::LineStats s = feeler::line_stats(grid.line(l));
    std::printf(" | %zu %2zu %3zu %4zu\n", s.clusters, s.widest_cluster, s.cluster_points, s.points);
  }

  // The stored descriptor normalises each metric to [0,1] (see line_metrics.hpp) so that objects of
  // different size and range compare: 56 floats, metric-major.
  const feeler::DescriptorView d = r.view();
  std::printf("\nnormalised  N     W     P     rho\n");
  for (std::size_t l = 0; l < d.lines(); ++l) {
    std::printf("line %2zu   %.3f %.3f %.3f %.3f\n", l, d.clusters(l), d.widest_cluster(l), d.cluster_points(l),
                d.density(l));
  }

  const feeler::LineStats top = feeler::line_stats(grid.line(0));
  const feeler::LineStats bottom = feeler::line_stats(grid.line(grid.lines() - 1));
  lesson::expect(r.counts.used == arch.size() && grid.total() == arch.size(), "every point lands in a bin");
  lesson::expect(top.clusters == 1 && top.widest_cluster == 16, "the bar fills the top line as one cluster");
  lesson::expect(bottom.clusters == 2, "the legs make two clusters in the bottom line");
  lesson::expect(d.values().size() == 56, "16 x 14 grid gives 4 x 14 = 56 values");
  std::printf("\nWhat to look at: N jumps from 1 to 2 where the legs start and rho drops with them.\n");
  // The 16/20/24 stripes are aliasing (1 cm points in 3.75 cm x 5 cm bins): real frames are noisier
  // still, which is why the memory compares whole descriptors with a tolerant metric (lesson 03).
  std::printf("The uneven counts (16, 20, 24) are aliasing of the 1 cm point spacing against the bins.\n");
  std::printf("lesson 02 done\n");
}
