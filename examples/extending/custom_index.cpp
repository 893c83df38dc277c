// Write your own memory index (early_abandon_index.hpp): the memory, leave-one-out and the agent take it as
// they take the built-in ones. Here it recalls as the brute-force index does; conformance_test.cpp checks it
// against the library's index conformance suite.
#include <cmath>
#include <cstdio>

#include "early_abandon_index.hpp"
#include "feeler/core/random.hpp"
#include "feeler/memory.hpp"

int main() {
  using namespace feeler;
  const DescriptorLayout layout = DescriptorLayout::plain(56);
  Memory<ScaledL1, EarlyAbandonIndex> mine(layout);
  Memory<ScaledL1> reference(layout);  // the brute-force index
  SplitMix64 rng(7);
  std::vector<float> v(layout.dimension);
  for (int r = 0; r < 400; ++r) {  // two labels, one shifted a little on every value
    const Label label = r % 2 ? Label::Traversable : Label::NotTraversable;
    for (float& x : v) x = rng.uniformf() + (label == Label::Traversable ? 0.2f : 0.0f);
    mine.add(v, label, r), reference.add(v, label, r);
  }
  std::size_t same = 0;
  for (int r = 0; r < 200; ++r) {
    for (float& x : v) x = rng.uniformf() + 0.1f;
    const Recall a = mine.recall(v), b = reference.recall(v);
    bool agree = a.label == b.label && a.neighbors.size() == b.neighbors.size();
    for (std::size_t i = 0; agree && i < a.neighbors.size(); ++i)
      agree = a.neighbors[i].id == b.neighbors[i].id &&
              std::abs(a.neighbors[i].distance - b.neighbors[i].distance) <= 1e-5f * b.neighbors[i].distance;
    same += agree;
  }
  std::printf("early-abandon index: %zu of 200 recalls as the brute-force index; leave-one-out %.3f and %.3f\n", same,
              leave_one_out(mine, 5).balanced_accuracy, leave_one_out(reference, 5).balanced_accuracy);
  return same == 200 ? 0 : 1;
}
