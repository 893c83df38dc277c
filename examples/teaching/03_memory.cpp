// Lesson 03: the experience memory of paper II.D: records, k-nearest recall, the vote, confidence.
// Look at: how k changes the answer, why confidence falls as far neighbours join the vote, what a
// tie gives (the safe side), and what an empty memory says.
#include <array>
#include <cstdio>

#include <feeler/descriptor/line_histogram.hpp>
#include <feeler/memory.hpp>

#include "lesson.hpp"

using Memory = feeler::PaperMemory<>;  // the paper's weighted L1 metric and similarity 1 - d, brute-force search
const feeler::DescriptorLayout kOneLine = feeler::LineHistogram<16, 1>().layout();  // N, W, P, rho of one line

void show(const char* title, const feeler::Recall& r) {
  std::printf("%s -> %s, confidence %.3f (traversable sum %.3f, not traversable sum %.3f%s), novelty %.3f\n", title,
              feeler::to_string(r.label), r.confidence, r.traversable_score, r.not_traversable_score,
              r.tie ? ", TIE" : "", r.novelty);
  for (const feeler::Neighbor& n : r.neighbors) {
    std::printf("    record %llu  %-15s  distance %.3f  similarity %.3f\n", static_cast<unsigned long long>(n.id),
                feeler::to_string(n.label), n.distance, n.similarity);
  }
}

int main() {
  std::printf("Lesson 03: memory recall and confidence\n\n");

  // One-line descriptors (N, W, P, rho) keep the arithmetic checkable by hand: with equal weights the
  // distance is the mean absolute difference, and similarity = 1 - distance. Real ones have 56 values.
  Memory memory(kOneLine);
  const std::array<float, 4> bush_a{0.5f, 0.3f, 0.2f, 0.6f}, bush_b{0.6f, 0.3f, 0.2f, 0.5f};
  const std::array<float, 4> rock_a{0.1f, 0.9f, 0.9f, 1.0f}, rock_b{0.1f, 0.8f, 0.9f, 0.9f},
      rock_c{0.2f, 0.9f, 0.8f, 1.0f};
  memory.add(bush_a, feeler::Label::Traversable, 0.0);
  memory.add(bush_b, feeler::Label::Traversable, 1.0);
  for (const auto& rock : {rock_a, rock_b, rock_c}) memory.add(rock, feeler::Label::NotTraversable, 2.0);
  std::printf("memory: %zu traversable (bushes, ids 1-2), %zu not traversable (rocks, ids 3-5)\n\n",
              memory.count(feeler::Label::Traversable), memory.count(feeler::Label::NotTraversable));

  // A new object a bit like the bushes, a bit like the rocks. The vote sums similarities per label
  // (not neighbour counts), so near neighbours weigh more; confidence = winning sum / neighbours used.
  const std::array<float, 4> query{0.4f, 0.5f, 0.4f, 0.7f};
  const feeler::Recall k1 = memory.recall(query, 1), k3 = memory.recall(query, 3), k5 = memory.recall(query, 5);
  show("k = 1", k1);
  show("k = 3", k3);
  show("k = 5", k5);

  // A tie: two records equally far, one of each label. The rule picks NotTraversable, the safe side:
  // a wrong "not traversable" costs a detour, a wrong "traversable" can strand the robot.
  Memory pair(kOneLine);
  pair.add(std::array<float, 4>{0.75f, 0.5f, 0.5f, 0.5f}, feeler::Label::Traversable, 0.0);
  pair.add(std::array<float, 4>{0.25f, 0.5f, 0.5f, 0.5f}, feeler::Label::NotTraversable, 0.0);
  const feeler::Recall tie = pair.recall(std::array<float, 4>{0.5f, 0.5f, 0.5f, 0.5f}, 2);
  std::printf("\n");
  show("tie, k = 2", tie);

  // An empty memory knows nothing: Unknown, confidence 0, novelty infinite. The robot must probe.
  const feeler::Recall empty = Memory(kOneLine).recall(query, 3);
  std::printf("\n");
  show("empty memory", empty);

  lesson::expect(k1.label == feeler::Label::Traversable && k3.label == feeler::Label::Traversable,
                 "the nearest bushes win at k = 1 and k = 3");
  lesson::expect(k5.label == feeler::Label::NotTraversable, "three rocks outvote two bushes at k = 5");
  lesson::expect(k1.confidence > k3.confidence && k3.confidence > k5.confidence, "confidence falls with k");
  lesson::expect(tie.tie && tie.label == feeler::Label::NotTraversable, "a tie is not traversable");
  lesson::expect(empty.label == feeler::Label::Unknown && empty.confidence == 0.0f, "empty memory is Unknown");
  std::printf("\nWhat to look at: k = 5 flips the answer; the low confidence says how little to trust it.\n");
  std::printf("lesson 03 done\n");
}
