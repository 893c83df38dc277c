// Write your own descriptor (silhouette_profile.hpp) and run it through memory, evaluation, journal and agent.
#include <cstdio>
#include <filesystem>

#include "../common/descriptor_evaluation.hpp"
#include "../common/labelled_views.hpp"
#include "feeler/agent.hpp"
#include "silhouette_profile.hpp"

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
  std::printf("agent ready: memory of %zu-value descriptors\n", agent.memory().layout().dimension);
}
