// What a descriptor is, in the words the memory understands: name, version, dimension and named
// blocks (paper II.C-D). Descriptors state it; metrics weight its blocks; journals store its id.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "feeler/core/check.hpp"

namespace feeler {

/// A named range of a descriptor's values that a metric can weight as one (the line histogram's N, W, P, rho).
struct DescriptorBlock {
  std::string name;
  std::size_t offset = 0;
  std::size_t size = 0;
  /// The block's share of a weighted distance when the user gives no weights (relative; the metric normalises).
  float weight = 1.0f;
  /// A typical difference between two objects in this block's units. A metric that scales each value by the
  /// spread of the memory's records uses it as the floor of that spread (a value the records never vary in
  /// would otherwise get an infinite weight).
  float nominal_scale = 1.0f;
};

/// The layout of a descriptor's values. `id()` names it completely: a memory refuses records of another id.
struct DescriptorLayout {
  std::string name;     ///< e.g. "line_histogram"
  std::string version;  ///< changes whenever the values change meaning, e.g. "v1"
  std::size_t dimension = 0;
  std::vector<DescriptorBlock> blocks;  ///< in order, back to back, covering [0, dimension)

  /// One block "values" over `dimension` values: the layout of a descriptor nobody described.
  static DescriptorLayout plain(std::size_t dimension, std::string name = "plain", std::string version = "v1") {
    return {std::move(name), std::move(version), dimension, {{"values", 0, dimension, 1.0f, 1.0f}}};
  }

  /// "name/version[dimension]{block=offset+size*weight~nominal_scale,...}", every number exact: stable
  /// text for journals and error messages.
  std::string id() const {
    std::string s = name + "/" + version + "[" + std::to_string(dimension) + "]{";
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const DescriptorBlock& k = blocks[b];
      s += (b ? "," : "") + k.name + "=" + std::to_string(k.offset) + "+" + std::to_string(k.size) + "*" +
           exact(k.weight) + "~" + exact(k.nominal_scale);
    }
    return s + "}";
  }

  /// The block called `block_name`, if any.
  std::optional<std::size_t> find(std::string_view block_name) const {
    for (std::size_t b = 0; b < blocks.size(); ++b)
      if (blocks[b].name == block_name) return b;
    return std::nullopt;
  }

  /// Throws InvalidArgument unless the blocks tile [0, dimension) with unique names, positive weights and scales.
  void validate(const char* where) const {
    FEELER_CHECK(!name.empty() && !version.empty(), where, "a descriptor layout needs a name and a version");
    FEELER_CHECK(dimension > 0, where, "descriptor layout '" + name + "' has dimension 0");
    FEELER_CHECK(!blocks.empty(), where, "descriptor layout '" + name + "' has no blocks");
    std::size_t next = 0;
    float weights = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const DescriptorBlock& k = blocks[b];
      FEELER_CHECK(!k.name.empty() && k.name.find_first_of("=+*~,{}[]") == std::string::npos, where,
                   "block names must be non-empty and free of = + * ~ , { } [ ]: '" + k.name + "'");
      FEELER_CHECK(k.offset == next && k.size > 0, where,
                   "block '" + k.name + "' must start at " + std::to_string(next) + " and hold at least one value");
      FEELER_CHECK(std::isfinite(k.weight) && k.weight >= 0, where, "block '" + k.name + "' weight must be >= 0");
      FEELER_CHECK(std::isfinite(k.nominal_scale) && k.nominal_scale > 0, where,
                   "block '" + k.name + "' nominal_scale must be > 0");
      for (std::size_t c = 0; c < b; ++c)
        FEELER_CHECK(blocks[c].name != k.name, where, "two blocks are named '" + k.name + "'");
      next += k.size;
      weights += k.weight;
    }
    FEELER_CHECK(weights > 0, where, "the blocks of '" + name + "' all have weight 0");
    FEELER_CHECK(next == dimension, where,
                 "the blocks of '" + name + "' cover " + std::to_string(next) + " values, the dimension is " +
                     std::to_string(dimension));
  }

 private:
  static std::string exact(float v) {  // %.9g round-trips every float
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
    return buf;
  }
};

/// The layout of `parts` side by side: each part's blocks keep their names behind the part's name
/// ("line_histogram.N") and their relative weights; each part's block weights are scaled to sum to the part's
/// weight, so a part's share of a weighted distance does not depend on how many blocks it has.
struct WeightedLayout {
  DescriptorLayout layout;
  float weight = 1.0f;
};
/// Its name and version join the parts' ("line_histogram+local_geometry", "v1+v1").
inline DescriptorLayout concatenate(const std::vector<WeightedLayout>& parts) {
  DescriptorLayout out{"", "", 0, {}};
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const DescriptorLayout& l = parts[p].layout;
    out.name += (p ? "+" : "") + l.name;
    out.version += (p ? "+" : "") + l.version;
    double sum = 0;
    for (const DescriptorBlock& b : l.blocks) sum += b.weight;
    const double scale = sum > 0 ? parts[p].weight / sum : 0.0;
    for (const DescriptorBlock& b : l.blocks)
      out.blocks.push_back({l.name + "." + b.name, out.dimension + b.offset, b.size,
                            static_cast<float>(b.weight * scale), b.nominal_scale});
    out.dimension += l.dimension;
  }
  return out;
}

}  // namespace feeler
