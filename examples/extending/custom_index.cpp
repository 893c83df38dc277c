// Write your own memory index: a scan that abandons a record as soon as its partial distance exceeds the k-th
// best found so far (early abandoning; it pays for long descriptors). A MemoryIndex is built once over the
// memory's store and metric, is told of every change (sync), and writes the nearest live records into the
// caller's span, nearest first, equal distances by lowest id. The memory, leave-one-out and the agent then take it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include "feeler/core/random.hpp"
#include "feeler/memory.hpp"

template <feeler::SeparableMetric M>  // partial sums need the metric's per-dimension terms
class EarlyAbandonIndex {
 public:
  static constexpr const char* name = "early_abandon";
  struct Settings {};
  EarlyAbandonIndex(const feeler::RecordStore& store, const M& metric, const Settings& = {})
      : store_(&store), metric_(&metric) {}
  void sync() {}  // nothing cached: every search reads the store as it is now

  std::size_t search(const float* q, std::span<feeler::Neighbor> out, std::size_t skip = feeler::kNoSlot) const {
    // out[0, n) is a max-heap on (accumulated terms, id): out[0] is the worst of the best so far.
    const auto before = [](const feeler::Neighbor& a, const feeler::Neighbor& b) {
      return std::tie(a.distance, a.id) < std::tie(b.distance, b.id);
    };
    std::size_t n = 0;
    for (std::size_t s = 0; s < store_->slots(); ++s) {
      if (!store_->alive(s) || s == skip) continue;
      const float bound = n == out.size() ? out[0].distance : INFINITY;
      const float* row = store_->descriptor(s);
      float acc = 0;
      for (std::size_t i = 0; i < store_->dim() && acc <= bound; ++i) acc += metric_->term(q[i], row[i], i);
      const feeler::Neighbor candidate{store_->id(s), store_->label(s), 0.0f, acc};
      if (n < out.size()) {
        out[n++] = candidate;
        std::push_heap(out.begin(), out.begin() + n, before);
      } else if (before(candidate, out[0])) {
        std::pop_heap(out.begin(), out.begin() + n, before);
        out[n - 1] = candidate;
        std::push_heap(out.begin(), out.begin() + n, before);
      }
    }
    std::sort_heap(out.begin(), out.begin() + n, before);
    for (std::size_t i = 0; i < n; ++i) out[i].distance = metric_->to_distance(out[i].distance);
    return n;
  }

 private:
  const feeler::RecordStore* store_;
  const M* metric_;
};
static_assert(feeler::MemoryIndex<EarlyAbandonIndex<feeler::ScaledL1>, feeler::ScaledL1>);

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
