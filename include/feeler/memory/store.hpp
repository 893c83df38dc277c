// Contiguous record storage for the memory: descriptors back to back, labels and provenance alongside (paper II.D).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/core/label.hpp"
#include "feeler/memory/record.hpp"

namespace feeler {

/// Descriptor values must be finite and at most this large in magnitude, so that any built-in metric's sums
/// stay finite (a squared difference of 2e15 summed over a million values is still a float).
inline constexpr float kMaxDescriptorMagnitude = 1e15f;

namespace detail {
/// Bad descriptors are refused here, once, so the hot loops need no checks: size and finite values.
inline void check_descriptor(std::span<const float> d, std::size_t dim, const char* where) {
  FEELER_CHECK(d.size() == dim, where,
               "descriptor has " + std::to_string(d.size()) + " values, the memory expects " + std::to_string(dim));
  for (std::size_t i = 0; i < d.size(); ++i) {
    FEELER_CHECK(std::isfinite(d[i]) && std::fabs(d[i]) <= kMaxDescriptorMagnitude, where,
                 "descriptor value " + std::to_string(i) + " is " + std::to_string(d[i]) +
                     ": values must be finite and at most 1e15 in magnitude");
  }
}

/// A label a record can hold (Unknown and values outside the enum are refused).
inline void check_record_label(Label l, const char* where) {
  FEELER_CHECK(is_record_label(l), where,
               "a record's label must be Traversable or NotTraversable, got " +
                   (l == Label::Unknown ? std::string("Unknown (what a recall without evidence says; never stored)")
                                        : "the value " + std::to_string(static_cast<unsigned>(l))));
}
inline void check_source(Source s, const char* where) {
  FEELER_CHECK(is_valid(s), where,
               "source must be Probe, Stuck or External, got " + std::to_string(static_cast<unsigned>(s)));
}
}  // namespace detail

/// Records in id order, one slot each. Removal leaves a tombstone so slot positions (which indices
/// refer to) stay valid; `compact()` squeezes tombstones out and bumps `generation()`.
class RecordStore {
 public:
  explicit RecordStore(std::size_t dim) : dim_(dim) {
    FEELER_CHECK(dim > 0, "RecordStore", "descriptor dimension must be > 0");
  }

  std::size_t dim() const { return dim_; }
  std::size_t slots() const { return ids_.size(); }  ///< live and removed
  std::size_t size() const { return live_; }         ///< live records
  bool empty() const { return live_ == 0; }
  std::size_t count(Label l) const { return l == Label::Traversable ? traversable_ : live_ - traversable_; }
  /// Bumped whenever slot positions change (compaction): indices over the store rebuild then.
  std::uint64_t generation() const { return generation_; }

  const float* descriptor(std::size_t slot) const { return data_.data() + slot * dim_; }
  const float* data() const { return data_.data(); }
  RecordId id(std::size_t slot) const { return ids_[slot]; }
  Label label(std::size_t slot) const { return labels_[slot]; }
  bool alive(std::size_t slot) const { return alive_[slot] != 0; }
  const Provenance& provenance(std::size_t slot) const { return provenance_[slot]; }
  /// Bytes held per slot (descriptor, id, label, flag, provenance), for sizing a memory.
  std::size_t bytes_per_record() const {
    return dim_ * sizeof(float) + sizeof(RecordId) + sizeof(Label) + 1 + sizeof(Provenance);
  }

  /// Slot of the live record `id`, if any (ids are ascending, so a binary search).
  std::optional<std::size_t> find(RecordId id) const {
    const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
    if (it == ids_.end() || *it != id) return std::nullopt;
    const auto slot = static_cast<std::size_t>(it - ids_.begin());
    if (!alive(slot)) return std::nullopt;
    return slot;
  }

  Record record(std::size_t slot) const {
    return Record{std::vector<float>(descriptor(slot), descriptor(slot) + dim_), labels_[slot], provenance_[slot]};
  }

  /// Appends a checked descriptor; `p.id` must exceed every id stored so far.
  std::size_t append(std::span<const float> d, Label label, const Provenance& p) {
    detail::check_descriptor(d, dim_, "RecordStore::append");
    detail::check_record_label(label, "RecordStore::append");
    detail::check_source(p.source, "RecordStore::append");
    FEELER_CHECK(ids_.empty() || p.id > ids_.back(), "RecordStore::append",
                 "record ids must increase, got " + std::to_string(p.id) + " after " +
                     std::to_string(ids_.empty() ? 0 : ids_.back()));
    data_.insert(data_.end(), d.begin(), d.end());
    ids_.push_back(p.id);
    labels_.push_back(label);
    alive_.push_back(1);
    provenance_.push_back(p);
    ++live_;
    if (label == Label::Traversable) ++traversable_;
    return ids_.size() - 1;
  }

  void set_label(std::size_t slot, Label label) {
    detail::check_record_label(label, "RecordStore::set_label");
    FEELER_ASSERT(alive(slot));
    if (labels_[slot] == Label::Traversable) --traversable_;
    if (label == Label::Traversable) ++traversable_;
    labels_[slot] = label;
    ++provenance_[slot].relabels;
  }

  void remove(std::size_t slot) {
    FEELER_ASSERT(alive(slot));
    alive_[slot] = 0;
    --live_;
    if (labels_[slot] == Label::Traversable) --traversable_;
  }

  /// Oldest (lowest id) live record with label `l`, if any.
  std::optional<std::size_t> oldest(Label l) const {
    for (std::size_t s = 0; s < slots(); ++s)
      if (alive_[s] && labels_[s] == l) return s;
    return std::nullopt;
  }

  /// Drops tombstones when they are at least half of the slots (amortised O(1) per removal).
  bool compact_if_sparse() {
    const std::size_t dead = slots() - live_;
    if (dead < 64 || dead < live_) return false;
    std::size_t out = 0;
    for (std::size_t s = 0; s < slots(); ++s) {
      if (!alive_[s]) continue;
      if (out != s) {
        std::copy_n(descriptor(s), dim_, data_.begin() + static_cast<std::ptrdiff_t>(out * dim_));
        ids_[out] = ids_[s];
        labels_[out] = labels_[s];
        provenance_[out] = provenance_[s];
      }
      alive_[out] = 1;
      ++out;
    }
    data_.resize(out * dim_);
    ids_.resize(out);
    labels_.resize(out);
    alive_.resize(out);
    provenance_.resize(out);
    ++generation_;
    return true;
  }

 private:
  std::size_t dim_;
  std::vector<float> data_;
  std::vector<RecordId> ids_;
  std::vector<Label> labels_;
  std::vector<unsigned char> alive_;
  std::vector<Provenance> provenance_;
  std::size_t live_ = 0;
  std::size_t traversable_ = 0;
  std::uint64_t generation_ = 0;
};

}  // namespace feeler
