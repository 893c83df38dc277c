// N, W, P, rho of single lines and their normalisation, on hand-written bin rows.
#include <doctest/doctest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "feeler/descriptor/line_histogram_layout.hpp"
#include "feeler/descriptor/line_metrics.hpp"

using feeler::BinGridView;
using feeler::LineMetric;

TEST_CASE("line_stats counts clusters, widest run and most populated run") {
  // Clusters {2,1}, {3}, {1,1}: N = 3, W = 2, P = max(3, 3, 2) = 3, points = 8.
  const std::array<std::uint32_t, 8> row{2, 1, 0, 0, 3, 0, 1, 1};
  const auto s = feeler::line_stats(row);
  CHECK(s.clusters == 3);
  CHECK(s.widest_cluster == 2);
  CHECK(s.cluster_points == 3);
  CHECK(s.points == 8);
}

TEST_CASE("line_stats: the widest cluster need not be the most populated one") {
  // {1,1,1} is widest (3 bins, 3 points); {9} is most populated.
  const std::array<std::uint32_t, 6> row{1, 1, 1, 0, 9, 0};
  const auto s = feeler::line_stats(row);
  CHECK(s.clusters == 2);
  CHECK(s.widest_cluster == 3);
  CHECK(s.cluster_points == 9);
  CHECK(s.points == 12);
}

TEST_CASE("line_stats: empty, full and edge-touching lines") {
  const std::array<std::uint32_t, 4> empty{0, 0, 0, 0};
  CHECK(feeler::line_stats(empty).clusters == 0);
  CHECK(feeler::line_stats(empty).widest_cluster == 0);
  CHECK(feeler::line_stats(empty).cluster_points == 0);
  const std::array<std::uint32_t, 4> full{1, 2, 3, 4};
  CHECK(feeler::line_stats(full).clusters == 1);
  CHECK(feeler::line_stats(full).widest_cluster == 4);
  CHECK(feeler::line_stats(full).cluster_points == 10);
  const std::array<std::uint32_t, 5> edges{5, 0, 0, 0, 7};  // runs at both ends must each close
  CHECK(feeler::line_stats(edges).clusters == 2);
  CHECK(feeler::line_stats(edges).cluster_points == 7);
}

TEST_CASE("write_line_descriptor normalises by the documented rules, metric-major") {
  // 8 columns x 2 lines. Line 0 = {2,1,0,0,3,0,1,1}: N 3, W 2, P 3, 8 points.
  // Line 1 = {0,0,0,0,0,0,0,5}: N 1, W 1, P 5, 5 points. Densest line: 8 points. ceil(8/2) = 4.
  const std::vector<std::uint32_t> bins{2, 1, 0, 0, 3, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 5};
  std::array<float, 8> out{};
  feeler::write_line_descriptor(BinGridView(bins, 8, 2), out);
  const std::array<float, 8> expected{3.f / 4, 1.f / 4,   // N_0, N_1
                                      2.f / 8, 1.f / 8,   // W_0, W_1
                                      3.f / 8, 5.f / 8,   // P_0, P_1
                                      8.f / 8, 5.f / 8};  // rho_0, rho_1
  for (std::size_t i = 0; i < out.size(); ++i) CHECK(out[i] == expected[i]);
  const feeler::DescriptorView v(out);
  CHECK(v.lines() == 2);
  CHECK(v.clusters(0) == 3.f / 4);
  CHECK(v.widest_cluster(1) == 1.f / 8);
  CHECK(v.cluster_points(1) == 5.f / 8);
  CHECK(v.density(0) == 1.f);
  CHECK(v.metric(LineMetric::cluster_points).data() == out.data() + 4);
  CHECK_THROWS_AS(v.at(LineMetric::density, 2), feeler::InvalidArgument);
}

TEST_CASE("the most fragmented line reaches N = 1 for even and odd column counts") {
  const std::vector<std::uint32_t> even{1, 0, 1, 0, 1, 0, 1, 0};  // 4 clusters / ceil(8/2)
  const std::vector<std::uint32_t> odd{1, 0, 1, 0, 1};            // 3 clusters / ceil(5/2)
  std::array<float, 4> out{};
  feeler::write_line_descriptor(BinGridView(even, 8, 1), out);
  CHECK(out[0] == 1.f);
  feeler::write_line_descriptor(BinGridView(odd, 5, 1), out);
  CHECK(out[0] == 1.f);
  CHECK(out[1] == 1.f / 5);  // W
  CHECK(out[2] == 1.f / 3);  // P: 1 of the 3 points of the (only, so densest) line
  CHECK(out[3] == 1.f);
}

TEST_CASE("an empty grid gives all zeros, never NaN") {
  const std::vector<std::uint32_t> bins(16 * 14, 0);
  std::array<float, 56> out;
  out.fill(-1.f);
  feeler::write_line_descriptor(BinGridView(bins, 16, 14), out);
  for (float v : out) CHECK(v == 0.f);
}

TEST_CASE("layout helpers and size checks") {
  CHECK(feeler::descriptor_dimension(14) == 56);
  CHECK(feeler::descriptor_index(LineMetric::clusters, 0, 14) == 0);
  CHECK(feeler::descriptor_index(LineMetric::widest_cluster, 0, 14) == 14);
  CHECK(feeler::descriptor_index(LineMetric::density, 13, 14) == 55);
  const std::vector<float> five(5, 0.f);
  CHECK_THROWS_AS(feeler::DescriptorView{five}, feeler::InvalidArgument);
  const std::vector<std::uint32_t> bins(6, 0);
  CHECK_THROWS_AS(BinGridView(bins, 4, 2), feeler::InvalidArgument);
  std::array<float, 4> wrong{};
  CHECK_THROWS_AS(feeler::write_line_descriptor(BinGridView(bins, 3, 2), wrong), feeler::InvalidArgument);
}
