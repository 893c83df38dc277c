// Fuzz target: the memory journal's loader. The first byte picks the mode: 0 takes the rest as the file; 1
// takes it as frame payloads ([u8 length][payload]...) behind a valid header, with lengths and CRCs made
// right, so the fuzzer gets past the checksums to the decoder and the replay (relabels of missing records,
// ids out of order, evictions, a record id of 2^64-1).
#include <feeler/persistence/crc32.hpp>
#include <feeler/persistence/persistent_memory.hpp>
#include <vector>

#include "fuzz/fuzz_support.hpp"

namespace {
using PM = feeler::PersistentMemory<>;
constexpr std::size_t kDim = 4;

PM::Settings settings() {
  PM::Settings s;
  s.memory.layout = feeler::DescriptorLayout::plain(kDim);
  s.memory.capacity = 6;  // evictions on replay too
  return s;
}

std::vector<unsigned char> header() {
  const PM::Settings s = settings();
  const feeler::ScaledL1 metric(s.memory.layout);
  const feeler::ExponentialSimilarity sim;
  return feeler::encode_header({kDim, s.memory.layout.id(), std::string(feeler::ScaledL1::name),
                                feeler::metric_settings_id(metric), std::string(feeler::ExponentialSimilarity::name),
                                sim.settings_id(), s.origin});
}

void put_u32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<unsigned char> file;
  if (data[0] % 2 == 0) {
    file.assign(data + 1, data + size);
  } else {
    file = header();
    for (std::size_t at = 1; at < size;) {
      const std::size_t n = std::min<std::size_t>(data[at], size - at - 1);
      const unsigned char* p = data + at + 1;
      const std::size_t start = file.size();
      put_u32(file, static_cast<std::uint32_t>(n));
      put_u32(file, feeler::crc32(file.data() + start, 4));
      file.insert(file.end(), p, p + n);
      put_u32(file, feeler::crc32(p, n));
      at += 1 + n;
    }
  }
  const std::string& path = feeler::fuzz::scratch("journal");
  feeler::fuzz::write_file(path, file.data(), file.size());
  try {
    const PM pm = PM::open_read_only(path, settings());
    const float q[kDim] = {0.25f, 0.5f, 0.75f, 1.0f};
    const feeler::Recall r = pm.recall(q);
    if (pm.size() > 0 && r.neighbors.empty()) std::abort();  // a loaded record must be recallable
  } catch (const feeler::JournalError&) {
  } catch (const feeler::InvalidArgument&) {
  }
  return 0;
}
