// The point-cloud concept and its built-in models: which types model PointCloud / ContiguousCloud,
// that every model reads back the reference points, and StridedView's validation.
#include <array>
#include <vector>

#include <doctest/doctest.h>

#include "feeler/cloud.hpp"
#include "support/cloud_fixtures.hpp"

namespace {

using feeler::ContiguousCloud;
using feeler::PointCloud;

template <class S>
constexpr bool models_as_documented() {
  using Vec = std::vector<Eigen::Vector3<S>>;
  using Mat = Eigen::Matrix<S, 3, Eigen::Dynamic>;
  using RowMat = Eigen::Matrix<S, 3, Eigen::Dynamic, Eigen::RowMajor>;
  using Arr = std::vector<std::array<S, 3>>;
  using View = feeler::StridedView<S>;
  static_assert(PointCloud<Vec> && ContiguousCloud<Vec>);
  static_assert(PointCloud<Mat> && ContiguousCloud<Mat>);
  static_assert(PointCloud<Arr> && ContiguousCloud<Arr>);
  static_assert(PointCloud<View> && ContiguousCloud<View>);
  static_assert(PointCloud<feeler::Cloud<S>> && ContiguousCloud<feeler::Cloud<S>>);
  static_assert(PointCloud<RowMat> && !ContiguousCloud<RowMat>, "row-major: x, y, z of a point are not adjacent");
  static_assert(PointCloud<const Vec&> && ContiguousCloud<const Mat&>, "cv-ref qualified types model it too");
  static_assert(std::is_same_v<feeler::scalar_t<Vec>, S> && std::is_same_v<feeler::scalar_t<View>, S>);
  return true;
}
static_assert(models_as_documented<float>() && models_as_documented<double>());
static_assert(!PointCloud<int> && !PointCloud<std::vector<float>> && !PointCloud<std::vector<int>>);
static_assert(!PointCloud<std::vector<std::array<int, 3>>> && !PointCloud<Eigen::Matrix<float, 2, Eigen::Dynamic>>);
static_assert(!PointCloud<std::vector<Eigen::Vector2f>>);

}  // namespace

TEST_CASE_TEMPLATE("every model reads back the reference points, through size/point and the fast path", M,
                   FEELER_ALL_CLOUD_MODELS) {
  using S = typename M::Scalar;
  const auto ref = feeler::test::random_cloud<S>(11, {.n = 257});
  const M model(ref);
  const auto& cloud = model.cloud();
  REQUIRE(feeler::size(cloud) == ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Eigen::Matrix<S, 3, 1> p = feeler::point(cloud, i);
    // NaN != NaN: compare bit patterns.
    CHECK(std::memcmp(p.data(), ref[i].data(), sizeof(S) * 3) == 0);
  }
  // The loop every operation uses visits the same points in index order.
  std::size_t next = 0;
  bool same = true;
  feeler::for_each_point(cloud, [&](std::size_t i, const Eigen::Matrix<S, 3, 1>& p) {
    same = same && i == next++ && std::memcmp(p.data(), ref[i].data(), sizeof(S) * 3) == 0;
  });
  CHECK(same);
  CHECK(next == ref.size());
  if constexpr (ContiguousCloud<decltype(cloud)>) {
    const auto view = feeler::strided(cloud);
    REQUIRE(view.size() == ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) CHECK(std::memcmp(view[i].data(), ref[i].data(), sizeof(S) * 3) == 0);
  }
}

TEST_CASE_TEMPLATE("empty models have size 0 and a valid (null) fast path", M, FEELER_ALL_CLOUD_MODELS) {
  const M model(feeler::test::Ref<typename M::Scalar>{});
  CHECK(feeler::size(model.cloud()) == 0);
  std::size_t visits = 0;
  feeler::for_each_point(model.cloud(), [&](std::size_t, const auto&) { ++visits; });
  CHECK(visits == 0);
}

TEST_CASE_TEMPLATE("StridedView rejects a stride below one triple and null data with points", S, float, double) {
  std::vector<S> buffer(12, S(1));
  CHECK_THROWS_AS(feeler::StridedView<S>(buffer.data(), 4, 3 * sizeof(S) - 1), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::StridedView<S>(buffer.data(), 4, 0), feeler::InvalidArgument);
  CHECK_THROWS_WITH_AS(feeler::StridedView<S>(nullptr, 1, 3 * sizeof(S)), doctest::Contains("StridedView"),
                       feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::StridedView<S>::from_bytes(nullptr, 2, 3 * sizeof(S), 4), feeler::InvalidArgument);
  CHECK_THROWS_AS(feeler::StridedView<S>::from_bytes(buffer.data(), 2, 2 * sizeof(S)), feeler::InvalidArgument);
  // Valid corner cases: exactly one triple, an empty view over null, and a default view.
  CHECK_NOTHROW(feeler::StridedView<S>(buffer.data(), 4, 3 * sizeof(S)));
  CHECK(feeler::StridedView<S>(nullptr, 0, 3 * sizeof(S)).size() == 0);
  CHECK(feeler::StridedView<S>::from_bytes(nullptr, 0, 64).size() == 0);
  CHECK(feeler::StridedView<S>().size() == 0);
  // A stride of exactly three scalars reads consecutive triples.
  for (std::size_t i = 0; i < buffer.size(); ++i) buffer[i] = static_cast<S>(i);
  const feeler::StridedView<S> packed(buffer.data(), 4, 3 * sizeof(S));
  CHECK(packed[3] == Eigen::Matrix<S, 3, 1>(9, 10, 11));
  // from_bytes applies the offset in bytes, not in scalars.
  const auto shifted = feeler::StridedView<S>::from_bytes(buffer.data(), 2, 6 * sizeof(S), 2 * sizeof(S));
  CHECK(shifted[0] == Eigen::Matrix<S, 3, 1>(2, 3, 4));
  CHECK(shifted[1] == Eigen::Matrix<S, 3, 1>(8, 9, 10));
}
