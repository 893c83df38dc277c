// Write your own descriptor: 36 column heights of the object's silhouette in centimetres (-5 where a column is
// empty) and its width in centimetres, 37 values in [-5, 200]. A Descriptor states its layout and describes
// any PointCloud; the memory, its journal, leave-one-out, weight tuning, the agent and feeler_evaluate's
// evaluation then take it as they take the built-in ones.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "../common/descriptor_evaluation.hpp"
#include "../common/labelled_views.hpp"
#include "feeler/agent.hpp"

struct SilhouetteProfile {
  feeler::DescriptorLayout layout_{
      "silhouette_profile", "v1", 37, {{"heights", 0, 36, 1.0f, 5.0f}, {"width", 36, 1, 0.5f, 10.0f}}};
  const feeler::DescriptorLayout& layout() const { return layout_; }  // blocks: name, offset, size, weight, nominal

  template <feeler::PointCloud C>  // the object's points, levelled ground frame: a point's height is -y
  void describe(const C& cloud, std::span<float> out) const {
    float x0 = 1e9f, x1 = -1e9f;
    for (std::size_t i = 0; i < feeler::size(cloud); ++i)
      if (const auto p = feeler::point(cloud, i); p.allFinite())
        x0 = std::min<float>(x0, p.x()), x1 = std::max<float>(x1, p.x());
    std::fill(out.begin(), out.end(), -5.0f);
    out[36] = x1 >= x0 ? std::min(200.0f, 100 * (x1 - x0)) : 0.0f;
    for (std::size_t i = 0; i < feeler::size(cloud); ++i) {
      const auto p = feeler::point(cloud, i);
      if (!p.allFinite()) continue;
      const auto c = std::min<std::size_t>(35, static_cast<std::size_t>(36 * (p.x() - x0) / std::max(x1 - x0, 1e-6f)));
      out[c] = std::clamp(std::max(out[c], -100.0f * static_cast<float>(p.y())), -5.0f, 200.0f);
    }
  }
};
static_assert(feeler::Descriptor<SilhouetteProfile>);

int main() {
  using namespace feeler;
  const SilhouetteProfile profile;
  feeler_examples::SegmentData data;  // simulated Kinect views, two instances of each kind, one group each
  data.has_groups = true;
  for (auto kind : feeler_examples::study_kinds())
    for (std::uint64_t i = 1; i <= 2; ++i) {
      const auto v = feeler_examples::kinect_sample(kind, i, 0, feeler_examples::KinectVariant::Clean);
      data.clouds.push_back(v.points), data.labels.push_back(v.label), data.groups.push_back(data.group_names.size());
      data.group_names.push_back(std::string(sim::to_string(kind)) + std::to_string(i));
    }
  // Memory (kd-tree), leave-one-out, weight tuning and feeler_evaluate's evaluation.
  feeler_examples::evaluate_descriptor<Memory<ScaledL1, KdTreeIndex>>("silhouette_profile", profile, "kd-tree", data,
                                                                      5);
  Memory<> memory(profile.layout());
  for (std::size_t i = 0; i < data.clouds.size(); ++i) memory.add(describe(profile, data.clouds[i]), data.labels[i], 0);
  const WeightTuning tuned = tune_weights(memory, {});
  std::printf("\ntuned weights heights %.2f width %.2f, leave-one-out balanced accuracy %.2f\n", tuned.weights[0],
              tuned.weights[1], tuned.evaluation.balanced_accuracy);
  // The journal stores the layout: a memory file of this descriptor is refused for any other.
  const std::string path = (std::filesystem::temp_directory_path() / "silhouette.journal").string();
  std::filesystem::remove(path);
  {
    auto pm = PersistentMemory<>::open(path, {.memory = {.layout = profile.layout()}});
    pm.add(describe(profile, data.clouds[0]), data.labels[0], 0);
  }
  std::printf("reopened: %zu record, layout %s\n",
              PersistentMemory<>::open(path, {.memory = {.layout = profile.layout()}}).size(),
              profile.layout().id().c_str());
  std::filesystem::remove(path);
  // The agent: the descriptor is a template argument, the memory takes its layout.
  Agent<SilhouetteProfile> agent(AgentSettings{}, profile);
  std::printf("agent ready: memory of %zu-value descriptors\n", agent.memory.layout().dimension);
}
