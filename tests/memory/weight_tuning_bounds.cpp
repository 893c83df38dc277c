// tune_weights refuses search settings that would overflow the weights, run for hours or abort on allocation,
// with an error naming the bound; settings at the bounds still run.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <feeler/memory/memory.hpp>
#include <feeler/memory/weight_tuning.hpp>

#include "memory/helpers.hpp"

using namespace feeler;

namespace {
/// `n` records of `blocks` one-value blocks, alternating labels. The paper's memory: no metric to refit per add.
PaperMemory<> blocky_memory(std::size_t blocks, std::size_t n) {
  DescriptorLayout l{"blocky", "v1", blocks, {}};
  for (std::size_t b = 0; b < blocks; ++b)  // not "b" + to_string(b): gcc 12 warns (-Wrestrict, a false positive)
    l.blocks.push_back({std::string("b").append(std::to_string(b)), b, 1, 1.0f, 1.0f});
  test::SplitMix g{7};
  PaperMemory<> m(l);
  for (std::size_t i = 0; i < n; ++i)
    m.add(test::random_descriptor(g, blocks), i % 2 ? Label::Traversable : Label::NotTraversable, double(i));
  return m;
}
}  // namespace

TEST_CASE("tune_weights: the factor list is bounded in length and value") {
  const PaperMemory<> m = blocky_memory(3, 12);
  CHECK_THROWS_WITH_AS(tune_weights(m, {.factors = std::vector<float>(WeightTuning::kMaxFactors + 1, 2.0f)}),
                       doctest::Contains("more than the 100 allowed"), InvalidArgument);
  for (float bad : {1000.5f, 1e30f, std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::quiet_NaN(), -0.5f}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(tune_weights(m, {.factors = {0.5f, bad}}), doctest::Contains("[0, 1000]"), InvalidArgument);
  }
  // At the bounds the search runs: 100 factors, and the largest factor, give normalised finite weights.
  std::vector<float> many(WeightTuning::kMaxFactors);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = 0.05f * float(i);
  for (const std::vector<float>& factors : {many, std::vector<float>{0.0f, WeightTuning::kMaxFactor}}) {
    const WeightTuning t = tune_weights(m, {.rounds = 1, .factors = factors});
    REQUIRE(t.weights.size() == 3);
    double sum = 0;
    for (float w : t.weights) {
      CHECK(std::isfinite(w));
      sum += w;
    }
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-5));
  }
}

TEST_CASE("tune_weights: a pair table above 2^28 values is refused before it is allocated") {
  // 1000 records of 600 blocks: 499500 pairs * 600 = 3.0e8 values (1.2 GB) > 2^28.
  const PaperMemory<> m = blocky_memory(600, 1000);
  CHECK_THROWS_WITH_AS(tune_weights(m, {.max_records = 1000}), doctest::Contains("2^28"), InvalidArgument);
}
