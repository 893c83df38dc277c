// Generic RANSAC (paper II.B: "a RANSAC procedure ... to extract the pose of the end-effector";
// thesis 3.2) over any model of the RansacModel concept, seeded, with the adaptive stopping rule.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/geometry/detail/random_index.hpp"

namespace feeler {

/// A model RANSAC can estimate (the model/estimator split of PCL's sample_consensus):
///   using Params = ...;                          // one hypothesis
///   static constexpr std::size_t sample_size;   // points in a minimal sample
///   std::size_t size() const;                    // data points
///   std::optional<Params> fit(std::span<const std::uint32_t> sample) const;   // nullopt: degenerate
///                                                // sample or a hypothesis breaking the model's limits
///   double distance(const Params&, std::size_t i) const;                   // >= 0, in data units
///   std::optional<Params> refine(const Params&, std::span<const std::uint32_t> inliers) const;
///                                                // least squares on the inliers; nullopt if the refit
///                                                // breaks the model's limits
/// Optional: bool accept(const Params&, std::span<const std::uint32_t> inliers) const;
///   a test on the consensus set (e.g. how the inliers cover a sphere), applied to every
///   hypothesis that would become the best and to every refit; a refused one does not count.
template <class M>
concept RansacModel = requires(const M& m, std::span<const std::uint32_t> idx, const typename M::Params& params,
                               std::size_t i) {
  typename M::Params;
  { M::sample_size } -> std::convertible_to<std::size_t>;
  { m.size() } -> std::convertible_to<std::size_t>;
  { m.fit(idx) } -> std::same_as<std::optional<typename M::Params>>;
  { m.distance(params, i) } -> std::convertible_to<double>;
  { m.refine(params, idx) } -> std::same_as<std::optional<typename M::Params>>;
};

/// Optional: bool draw_sample(std::mt19937_64&, std::span<std::uint32_t> out) const; the model
///   draws its own minimal sample (e.g. points near each other); false: no sample this time.
template <class M>
concept RansacModelWithSampler = RansacModel<M> &&
    requires(const M& m, std::mt19937_64& rng, std::span<std::uint32_t> out) {
  { m.draw_sample(rng, out) } -> std::convertible_to<bool>;
};

template <class M>
concept RansacModelWithAccept = RansacModel<M> &&
    requires(const M& m, const typename M::Params& params, std::span<const std::uint32_t> idx) {
  { m.accept(params, idx) } -> std::convertible_to<bool>;
};

/// Optional, both or neither (the inlier scans; without them RANSAC calls distance per point):
///   std::size_t count_inliers(const Params&, double threshold, std::size_t to_beat) const;
///     the points with distance <= threshold when there are more than to_beat, else any number
///     <= to_beat (the scan may stop once the rest cannot lift the count above to_beat);
///   void collect_inliers(const Params&, double threshold, std::vector<std::uint32_t>& out) const;
///     their indices, ascending, in out (cleared first).
/// Both must decide point for point as distance(params, i) <= threshold: a faster test, not another.
template <class M>
concept RansacModelWithCount = RansacModel<M> && requires(const M& m, const typename M::Params& params, double t,
                                                          std::size_t to_beat, std::vector<std::uint32_t>& out) {
  { m.count_inliers(params, t, to_beat) } -> std::convertible_to<std::size_t>;
  m.collect_inliers(params, t, out);
};

enum class RansacStatus {
  Found,         ///< a model with enough inliers
  TooFewPoints,  ///< fewer points than a minimal sample or than min_inliers
  NoConsensus,   ///< no hypothesis reached min_inliers / min_inlier_ratio: "no model here"
};

inline const char* to_string(RansacStatus s) {
  switch (s) {
    case RansacStatus::Found:
      return "found";
    case RansacStatus::TooFewPoints:
      return "too few points";
    case RansacStatus::NoConsensus:
      return "no consensus";
  }
  return "unknown";
}

/// What became of the least-squares refit of the best hypothesis.
enum class Refinement {
  NotRun,             ///< no model found, or refine_iterations == 0
  Accepted,           ///< the model is the refit
  RejectedLimits,     ///< the refit broke the model's limits or accept test: the sampled model is kept
  RejectedConsensus,  ///< the refit lost too many inliers: the sampled model is kept
};

template <class Params>
struct RansacResult {
  RansacStatus status = RansacStatus::TooFewPoints;
  std::optional<Params> model;         ///< set iff status == Found
  std::vector<std::uint32_t> inliers;  ///< of `model`, ascending
  std::size_t sampled_inliers = 0;     ///< inliers of the best sampled hypothesis, before the refit
  std::size_t iterations = 0;          ///< hypotheses drawn
  std::size_t rejected_samples = 0;    ///< draws whose fit was degenerate or broke the limits
  Refinement refinement = Refinement::NotRun;
  bool found() const { return status == RansacStatus::Found; }
};

class Ransac {
 public:
  struct Settings {
    /// A point is an inlier when model.distance <= inlier_threshold (data units: metres for
    /// spheres and rigid pairs). Not in the paper; 5 mm suits Kinect noise at 1 m (2-3 sigma).
    double inlier_threshold = 0.005;
    /// Stop once the chance that a better hypothesis was missed drops below 1 - confidence:
    /// iterations = log(1 - confidence) / log(1 - w^s), w the best inlier ratio so far, s the
    /// sample size (Fischler and Bolles). Not in the paper; 0.99 as PCL. 1: no adaptive stop,
    /// every one of max_iterations hypotheses is drawn (a fixed budget, as PCL at probability 1).
    double confidence = 0.99;
    std::size_t max_iterations = 1000;  ///< hard cap. Not in the paper.
    /// Acceptance: the best model needs at least this many inliers and this share of the points;
    /// below, the answer is "no model" rather than a bad one (in 1,000 points of clutter a sphere
    /// up to 25 cm catches some 3-5% by chance). Not in the paper.
    std::size_t min_inliers = 20;
    double min_inlier_ratio = 0.1;
    /// Least-squares refit rounds on the inliers (each recomputes the inliers). Not in the paper.
    std::size_t refine_iterations = 3;
    /// A refit is kept only if it still has this share of the sampled model's inliers (and the
    /// acceptance minimum): least squares must not trade the consensus for a lower residual.
    double refine_min_kept_ratio = 0.9;
  };

  Ransac() : Ransac(Settings{}) {}
  explicit Ransac(const Settings& s) : s_(s) {
    const char* where = "Ransac::Settings";
    FEELER_CHECK(std::isfinite(s.inlier_threshold) && s.inlier_threshold > 0, where,
                 "inlier_threshold must be finite and > 0");
    FEELER_CHECK(s.confidence > 0 && s.confidence <= 1, where, "confidence must lie in (0, 1]");
    FEELER_CHECK(s.max_iterations >= 1, where, "max_iterations must be >= 1");
    FEELER_CHECK(s.min_inlier_ratio >= 0 && s.min_inlier_ratio <= 1, where, "min_inlier_ratio must lie in [0, 1]");
    FEELER_CHECK(s.refine_min_kept_ratio >= 0 && s.refine_min_kept_ratio <= 1, where,
                 "refine_min_kept_ratio must lie in [0, 1]");
  }

  const Settings& settings() const { return s_; }

  /// Best model of `model`'s data. Same seed, same data: same result.
  template <RansacModel M>
  RansacResult<typename M::Params> run(const M& model, std::uint64_t seed) const {
    using Params = typename M::Params;
    constexpr std::size_t s = M::sample_size;
    static_assert(s >= 1, "a minimal sample holds at least one point");
    RansacResult<Params> out;
    const std::size_t n = model.size();
    FEELER_CHECK(n <= UINT32_MAX, "Ransac::run", "more than 2^32-1 data points");
    const std::size_t needed =
        std::max({s, s_.min_inliers, static_cast<std::size_t>(std::ceil(s_.min_inlier_ratio * double(n)))});
    if (n < needed) return out;

    std::mt19937_64 rng(seed);
    std::array<std::uint32_t, s> sample{};
    std::optional<Params> best;
    std::size_t best_count = 0;
    std::size_t budget = s_.max_iterations;
    std::vector<std::uint32_t> scratch;
    while (out.iterations < budget) {
      ++out.iterations;
      if constexpr (RansacModelWithSampler<M>) {
        if (!model.draw_sample(rng, std::span<std::uint32_t>(sample))) {
          ++out.rejected_samples;
          continue;
        }
      } else {
        detail::random_sample(rng, static_cast<std::uint32_t>(n), sample);
      }
      std::optional<Params> hypothesis = model.fit(std::span<const std::uint32_t>(sample));
      if (!hypothesis) {
        ++out.rejected_samples;
        continue;
      }
      const std::size_t count = count_inliers(model, *hypothesis, best_count);
      if (count <= best_count) continue;
      if constexpr (RansacModelWithAccept<M>) {
        collect_inliers(model, *hypothesis, scratch);
        if (!model.accept(*hypothesis, std::span<const std::uint32_t>(scratch))) {
          ++out.rejected_samples;
          continue;
        }
      }
      best_count = count;
      best = std::move(hypothesis);
      budget = std::min(budget, std::max(out.iterations, iterations_for(double(count) / double(n), s)));
    }

    out.status = RansacStatus::NoConsensus;
    if (!best || best_count < needed) return out;
    out.status = RansacStatus::Found;
    out.sampled_inliers = best_count;
    collect_inliers(model, *best, out.inliers);
    out.model = std::move(best);
    if (s_.refine_iterations == 0) return out;

    // Refit on the inliers, then re-check the limits (refine returns nullopt) and the consensus.
    const std::size_t keep =
        std::max(needed, static_cast<std::size_t>(std::ceil(s_.refine_min_kept_ratio * double(out.sampled_inliers))));
    std::vector<std::uint32_t> inliers;
    for (std::size_t round = 0; round < s_.refine_iterations; ++round) {
      std::optional<Params> refit = model.refine(*out.model, std::span<const std::uint32_t>(out.inliers));
      if (!refit) {
        if (out.refinement == Refinement::NotRun) out.refinement = Refinement::RejectedLimits;
        break;
      }
      collect_inliers(model, *refit, inliers);
      bool accepted = true;
      if constexpr (RansacModelWithAccept<M>) accepted = model.accept(*refit, std::span<const std::uint32_t>(inliers));
      if (!accepted) {
        if (out.refinement == Refinement::NotRun) out.refinement = Refinement::RejectedLimits;
        break;
      }
      if (inliers.size() < keep) {
        if (out.refinement == Refinement::NotRun) out.refinement = Refinement::RejectedConsensus;
        break;
      }
      out.refinement = Refinement::Accepted;
      out.model = std::move(refit);
      const bool settled = inliers == out.inliers;
      out.inliers.swap(inliers);
      if (settled) break;
    }
    return out;
  }

 private:
  /// Iterations after which a better sample is missed with probability below 1 - confidence.
  std::size_t iterations_for(double inlier_ratio, std::size_t sample_size) const {
    if (s_.confidence >= 1) return s_.max_iterations;  // a fixed budget
    const double all_inliers = std::pow(inlier_ratio, double(sample_size));
    if (all_inliers >= 1) return 1;
    const double denominator = std::log1p(-all_inliers);
    if (!(denominator < 0)) return s_.max_iterations;
    const double k = std::ceil(std::log(1 - s_.confidence) / denominator);
    return k >= double(s_.max_iterations) ? s_.max_iterations : std::max<std::size_t>(1, static_cast<std::size_t>(k));
  }

  /// Inliers of `params`; stops early (returning a lower bound <= to_beat) once the remaining
  /// points cannot lift the count above to_beat.
  template <class M>
  std::size_t count_inliers(const M& model, const typename M::Params& params, std::size_t to_beat) const {
    if constexpr (RansacModelWithCount<M>) return model.count_inliers(params, s_.inlier_threshold, to_beat);
    const std::size_t n = model.size();
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      count += model.distance(params, i) <= s_.inlier_threshold;
      if (count + (n - 1 - i) <= to_beat) return count;
    }
    return count;
  }

  template <class M>
  void collect_inliers(const M& model, const typename M::Params& params, std::vector<std::uint32_t>& out) const {
    if constexpr (RansacModelWithCount<M>) {
      model.collect_inliers(params, s_.inlier_threshold, out);
      return;
    }
    out.clear();
    for (std::size_t i = 0; i < model.size(); ++i)
      if (model.distance(params, i) <= s_.inlier_threshold) out.push_back(static_cast<std::uint32_t>(i));
  }

  Settings s_;
};

}  // namespace feeler
