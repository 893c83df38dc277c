// The demo's descriptor study: each built-in descriptor on the simulated data the robot would meet beyond
// the paper's setting (views of the same kinds through spinning LiDARs, degraded Kinect views), trained on one
// sensor and tested on another, and how well its recall confidence is calibrated. The data are drawn from the
// demo's seed, far from the seeds the recommended descriptor's defaults were chosen on (docs/decisions.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "../common/json.hpp"
#include "../common/labelled_views.hpp"
#include "feeler/descriptor.hpp"
#include "feeler/memory.hpp"

namespace field_trial {

using feeler_examples::Json;
using feeler_examples::KinectVariant;
using feeler_examples::View;

/// The labelled views of one replicate: instances 1..n of every kind are the training half ("A"), n+1..2n
/// the test half ("B"); each instance is seen twice (two approaches).
struct StudyData {
  std::map<std::string, std::vector<View>> sets;  // kinect_A, lidar_A (three LiDARs), vlp16_B, ...
};

inline StudyData make_study_data(std::uint64_t base, int instances) {
  StudyData d;
  const auto keep = [&](const std::string& name, View v) {
    if (v.points.size() >= 20) d.sets[name].push_back(std::move(v));  // as labelled data sets keep segments
  };
  const std::pair<const char*, feeler::sim::LidarSettings> lidars[3] = {{"vlp16", feeler::sim::LidarSettings::vlp16()},
                                                                        {"os1", feeler::sim::LidarSettings::os1_64()},
                                                                        {"hdl", feeler::sim::LidarSettings::hdl64e()}};
  for (const auto kind : feeler_examples::study_kinds())
    for (int i = 1; i <= 2 * instances; ++i)
      for (std::uint64_t v = 0; v < 2; ++v) {
        const std::uint64_t inst = base + static_cast<std::uint64_t>(i);
        const std::string half = i <= instances ? "_A" : "_B";
        keep("kinect" + half, feeler_examples::kinect_sample(kind, inst, v, KinectVariant::Clean));
        for (const auto& [name, lidar] : lidars) {
          View view = feeler_examples::lidar_sample(kind, inst, v, lidar);
          keep(std::string(name) + half, view);
          keep("lidar" + half, std::move(view));
        }
        if (half == "_B")
          for (KinectVariant var : {KinectVariant::Subsample2, KinectVariant::Subsample4, KinectVariant::Subsample8,
                                    KinectVariant::NoiseX2, KinectVariant::HalfOccluded})
            keep(to_string(var), feeler_examples::kinect_sample(kind, inst, v, var));
      }
  return d;
}

/// One study experiment: train on a set, test on another (or grouped leave-one-out on one).
struct StudyExperiment {
  const char* key;
  const char* title;
  const char* train;
  const char* test;  ///< nullptr: grouped leave-one-out on `train`
};
inline const std::vector<StudyExperiment>& study_experiments() {
  static const std::vector<StudyExperiment> e = {
      {"kinect_loo", "Kinect, leave object out", "kinect_A", nullptr},
      {"lidar_loo", "LiDARs, leave object out", "lidar_A", nullptr},
      {"kinect_to_lidar", "Kinect -> LiDARs", "kinect_A", "lidar_B"},
      {"lidar_to_kinect", "LiDARs -> Kinect", "lidar_A", "kinect_B"},
      {"lidars_to_vlp16", "OS1-64 + HDL-64E -> VLP-16", "os1hdl_A", "vlp16_B"},
      {"every_2nd_pixel", "Kinect -> every 2nd pixel", "kinect_A", "every 2nd pixel"},
      {"every_4th_pixel", "Kinect -> every 4th pixel", "kinect_A", "every 4th pixel"},
      {"every_8th_pixel", "Kinect -> every 8th pixel", "kinect_A", "every 8th pixel"},
      {"twice_the_noise", "Kinect -> twice the noise", "kinect_A", "twice the noise"},
      {"half_occluded", "Kinect -> half occluded", "kinect_A", "half occluded"},
  };
  return e;
}

/// A descriptor's results over the replicates.
struct DescriptorStudy {
  std::string name, memory;
  std::map<std::string, std::vector<double>> balanced;  // experiment key -> one value per replicate
  std::vector<feeler::Prediction> calibration;          // every prediction, for the reliability table
};

namespace detail {
struct Described {
  std::vector<float> values;
  feeler::Label label;
  std::uint64_t group;
};

template <class MemoryT, class D>
std::vector<feeler::Prediction> run_experiment(const D& descriptor, const std::vector<Described>& train,
                                               const std::vector<Described>* test) {
  MemoryT memory(descriptor.layout());
  std::map<feeler::RecordId, std::uint64_t> group_of;
  for (const auto& x : train) group_of[memory.add(x.values, x.label, 0, feeler::Source::External).id] = x.group;
  if (!test) return leave_one_out(memory, 5, [&](feeler::RecordId id) { return group_of.at(id); }).predictions;
  std::vector<feeler::Prediction> out;
  feeler::Recall r;
  for (const auto& x : *test) {
    memory.recall_into(x.values, r);
    out.push_back({0, x.group, x.label, r.label, r.confidence, r.novelty});
  }
  return out;
}
}  // namespace detail

template <class MemoryT, class D>
void study_descriptor(DescriptorStudy& out, const D& descriptor, const StudyData& data) {
  std::map<std::string, std::vector<detail::Described>> described;
  for (const auto& [name, views] : data.sets)
    for (const View& v : views)
      described[name].push_back(
          {feeler::describe(descriptor, v.points), v.label, v.instance * 64 + static_cast<std::uint64_t>(v.kind)});
  for (const char* part : {"os1_A", "hdl_A"})
    described["os1hdl_A"].insert(described["os1hdl_A"].end(), described[part].begin(), described[part].end());
  for (const StudyExperiment& e : study_experiments()) {
    const auto p =
        detail::run_experiment<MemoryT>(descriptor, described.at(e.train), e.test ? &described.at(e.test) : nullptr);
    out.balanced[e.key].push_back(feeler::score(p).balanced_accuracy);
    if (std::string(e.key) == "kinect_loo" || std::string(e.key) == "lidar_loo" ||
        std::string(e.key) == "kinect_to_lidar" || std::string(e.key) == "lidar_to_kinect")
      out.calibration.insert(out.calibration.end(), p.begin(), p.end());
  }
}

/// Ten equal confidence bands: how many predictions, the share right, their mean confidence; and the expected
/// calibration error (the bands' |share right - mean confidence| weighted by their counts).
struct Reliability {
  std::array<std::size_t, 10> n{};
  std::array<double, 10> right{}, confidence{};
  double ece = 0;
};
inline Reliability reliability(const std::vector<feeler::Prediction>& p) {
  Reliability r;
  for (const auto& x : p) {
    const auto b = static_cast<std::size_t>(std::min(9, static_cast<int>(x.confidence * 10)));
    ++r.n[b];
    r.right[b] += x.predicted == x.truth;
    r.confidence[b] += x.confidence;
  }
  for (std::size_t b = 0; b < 10; ++b) {
    if (!r.n[b]) continue;
    r.right[b] /= static_cast<double>(r.n[b]);
    r.confidence[b] /= static_cast<double>(r.n[b]);
    r.ece += static_cast<double>(r.n[b]) / static_cast<double>(p.size()) * std::abs(r.right[b] - r.confidence[b]);
  }
  return r;
}

inline double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}
inline double spread(const std::vector<double>& v) {  // min..max half-range
  if (v.empty()) return 0;
  return 0.5 * (*std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end()));
}

}  // namespace field_trial
