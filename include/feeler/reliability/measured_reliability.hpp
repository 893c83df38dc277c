// The default reliability model: the chance that memory is right, measured from the robot's own probes per
// context, per predicted label and per band of the recall's confidence, with a prior borrowed from the other
// contexts by an empirical-Bayes rule, and a change of context detected from a fall in reliability.
// docs/decisions.md "Reliability" has the formulas and why each default is what it is.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "feeler/core/check.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/reliability/beta.hpp"
#include "feeler/reliability/reliability_model.hpp"

namespace feeler {

class MeasuredReliability {
 public:
  struct Settings {
    /// Upper edges of the confidence bands, ascending in (0, 1): bands [0, e0), [e0, e1), ..., [e_last, 1].
    /// Evidence is counted per (context, predicted label, band).
    std::vector<float> confidence_edges{0.8f, 0.9f};
    /// Act "traversable" from memory only when P(right) reaches this: an obstacle taken as traversable is the
    /// costly error (the robot drives into it).
    double target_traversable = 0.97;
    double target_not_traversable = 0.9;  ///< act "not traversable" from memory when P(right) reaches this
    /// The estimate is the (1 - credibility) quantile of the posterior: a lower credible bound, so a handful of
    /// lucky recalls does not unlock acting.
    double credibility = 0.75;
    /// At most this many observations' worth of evidence is borrowed from the other contexts (fewer when they
    /// disagree with each other): a prior, not a copy.
    double prior_strength = 20;
    /// Check 2: a recall whose nearest record learned in this context (among its neighbours) is farther than
    /// this many spreads is novel here. Infinity: never.
    float max_context_novelty = 3.0f;
    /// Check 4: the share of would-be memory decisions probed anyway; it rises towards 1 as the change detector
    /// grows suspicious.
    double exploration_share = 0.1;
    /// Change detection, a CUSUM over the evidence where memory would have acted: the error rate a change
    /// raises memory's to (at least twice the measured one) ...
    double alarm_error = 0.25;
    /// ... and the log-likelihood ratio at which the context is taken as changed: evidence since the detector
    /// last stood at zero starts a new epoch of the context. Infinity: never.
    double alarm_threshold = 3;
    bool pool_lower_bands = true;
  };

  MeasuredReliability() : MeasuredReliability(Settings{}) {}
  explicit MeasuredReliability(const Settings& s) : settings_(validated(s)) {}

  const Settings& settings() const { return settings_; }

  ReliabilityVerdict judge(const ContextKey& context, const Recall& r) const {
    ReliabilityVerdict v;
    const Pool* pool = current(context);
    v.context_novelty = pool ? context_novelty(*pool, r) : std::numeric_limits<float>::infinity();
    if (r.label != Label::Traversable && r.label != Label::NotTraversable) {
      v.reason = "the memory has no vote";
      return v;
    }
    const std::size_t cell = cell_of(r.label, r.confidence);
    const Posterior p = pool ? pool->estimates[cell] : best_posterior(nullptr, cell);
    v.estimate = p.lower;
    v.target = target(r.label);
    v.evidence = static_cast<std::size_t>(p.n);
    v.novel = !(v.context_novelty <= settings_.max_context_novelty);
    v.reliable = v.estimate >= v.target;
    v.exploration_share = exploration(pool);
    // probes shorten with the trust earned here, never with more than the recall claims; nothing is earned
    // for a recall novel here
    v.probe_confidence =
        v.novel ? 0.0f : std::clamp(std::min(r.confidence, static_cast<float>(v.estimate)), 0.0f, 1.0f);
    if (v.novel) {
      v.reason = "nearest record of this context " + (std::isfinite(v.context_novelty)
                                                          ? std::to_string(v.context_novelty) + " spreads away"
                                                          : std::string("not among the neighbours"));
    } else {
      v.reason = "P(" + std::string(to_string(r.label)) + " right | here, confidence " + band(cell) +
                 ") >= " + std::to_string(v.estimate) + (v.reliable ? " >= " : " < ") + "target " +
                 std::to_string(v.target) + " (" + std::to_string(static_cast<long long>(p.n)) +
                 " observations here, " + std::to_string(p.borrowed) + " borrowed)";
    }
    return v;
  }

  /// Throws InvalidArgument for evidence no probe could give (a label outside the enum, an Unknown outcome, a
  /// confidence outside [0, 1], a NaN or negative novelty, a source outside the enum), the model unchanged.
  void observe(const Evidence& e) {
    const char* where = "MeasuredReliability::observe";
    const auto label = [](Label l) { return l == Label::Traversable || l == Label::NotTraversable; };
    FEELER_CHECK(label(e.predicted) || e.predicted == Label::Unknown, where, "predicted must be a label or Unknown");
    FEELER_CHECK(label(e.outcome), where, "outcome must be Traversable or NotTraversable");
    FEELER_CHECK(e.confidence >= 0 && e.confidence <= 1, where, "confidence must be in [0, 1]");
    FEELER_CHECK(e.novelty >= 0, where, "novelty must be >= 0 (+inf: nothing to compare with)");
    FEELER_CHECK(is_valid(e.source), where, "source must be Probe, Exploration or Stuck");
    const std::size_t epochs_before = pools_.size();
    count(e);
    // the counts of one label changed (a stuck correction: of the probe's label); a new epoch changes all
    if (pools_.size() != epochs_before) {
      refresh(Label::Traversable), refresh(Label::NotTraversable);
    } else if (e.predicted != Label::Unknown) {
      const auto it = e.record ? counted_.find(*e.record) : counted_.end();
      refresh(it != counted_.end() ? it->second.predicted : e.predicted);
    }
  }

  /// The epochs of a context so far: 1 plus the changes detected in it (0 for a context never observed).
  std::size_t epochs(const ContextKey& context) const {
    std::size_t n = 0;
    for (const Pool& p : pools_) n += p.key == context;
    return n;
  }
  /// Evidence observed in the current epoch of `context`.
  std::size_t evidence(const ContextKey& context) const {
    const Pool* p = current(context);
    return p ? p->evidence : 0;
  }

 private:
  struct Cell {
    double n = 0, right = 0;
  };
  struct Item {  // evidence since the detector last stood at zero
    std::size_t cell;
    bool right;
    std::optional<RecordId> record;
  };
  struct Posterior {
    double a = 1, b = 1, n = 0, borrowed = 0, lower = 0;
    double mean_error() const { return b / (a + b); }
  };
  struct Pool {  // one epoch of one context
    ContextKey key;
    std::vector<Cell> cells;
    std::set<RecordId> records;
    std::vector<Item> run;
    double detector = 0;
    std::size_t evidence = 0;
    std::vector<Posterior> estimates;  // per cell, refreshed after every observation (judge only reads them)
  };
  struct Counted {  // how a record's probe was counted, for a later stuck event
    std::size_t pool, cell;
    bool right;
    Label predicted;
  };

  /// Counts one evidence in its context's current epoch (and raises the detector's alarm).
  void count(const Evidence& e) {
    Pool& pool = current_or_new(e.context);
    const std::size_t pi = index_of(e.context);
    if (e.record) pool.records.insert(*e.record);
    if (e.predicted == Label::Unknown) return;  // an empty memory predicted nothing to test
    if (e.source == EvidenceSource::Stuck && e.record) {
      const auto it = counted_.find(*e.record);
      if (it != counted_.end()) {  // the object's probe said traversable: the stuck event corrects it
        Counted& c = it->second;
        const bool right = c.predicted == e.outcome;
        pools_[c.pool].cells[c.cell].right += (right ? 1 : 0) - (c.right ? 1 : 0);
        c.right = right;
        return;
      }
    }
    const std::size_t cell = cell_of(e.predicted, e.confidence);
    const bool right = e.predicted == e.outcome;
    const bool in_run = e.would_act_from_memory ? update_detector(pool, cell, right) : pool.detector > 0;
    pool.cells[cell].n += 1;
    pool.cells[cell].right += right;
    ++pool.evidence;
    if (e.record) counted_[*e.record] = {pi, cell, right, e.predicted};
    if (in_run)
      pool.run.push_back({cell, right, e.record});
    else
      pool.run.clear();
    if (pool.detector >= settings_.alarm_threshold) new_epoch(pi);
  }

  /// Every current epoch's estimates for label `l`, after its counts changed: each borrows from all the others.
  void refresh(Label l) {
    const std::size_t first = l == Label::Traversable ? bands() : 0;
    for (const auto& [key, i] : current_)
      for (std::size_t c = first; c < first + bands(); ++c) pools_[i].estimates[c] = best_posterior(&pools_[i], c);
  }
  Pool fresh_pool(const ContextKey& key) const {
    Pool p{key, std::vector<Cell>(2 * bands()), {}, {}, 0, 0, {}};
    p.estimates.resize(p.cells.size());
    return p;
  }

  std::size_t bands() const { return settings_.confidence_edges.size() + 1; }
  std::size_t cell_of(Label l, float confidence) const {
    const auto& e = settings_.confidence_edges;
    const std::size_t b = !(confidence >= 0)  // NaN: the lowest band, never the top one
                              ? 0
                              : static_cast<std::size_t>(std::upper_bound(e.begin(), e.end(), confidence) - e.begin());
    return (l == Label::Traversable ? bands() : 0) + b;
  }
  std::string band(std::size_t cell) const {
    const auto& e = settings_.confidence_edges;
    const std::size_t b = cell % bands();
    std::string out("[");  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "[" + std::string
    out += std::to_string(b == 0 ? 0.0f : e[b - 1]);
    out += ", ";
    out += b == e.size() ? std::string("1]") : std::to_string(e[b]) + ")";
    return out;
  }
  double target(Label l) const {
    return l == Label::Traversable ? settings_.target_traversable : settings_.target_not_traversable;
  }

  const Pool* current(const ContextKey& c) const {
    const auto it = current_.find(c);
    return it == current_.end() ? nullptr : &pools_[it->second];
  }
  std::size_t index_of(const ContextKey& c) const { return current_.at(c); }
  Pool& current_or_new(const ContextKey& c) {
    const auto [it, inserted] = current_.try_emplace(c, pools_.size());
    if (inserted) {
      pools_.push_back(fresh_pool(c));
      refresh(Label::Traversable), refresh(Label::NotTraversable);
    }
    return pools_[it->second];
  }

  float context_novelty(const Pool& pool, const Recall& r) const {
    float best = std::numeric_limits<float>::infinity();
    for (const Neighbor& nb : r.neighbors) {
      if (!pool.records.count(nb.id)) continue;
      const float nov = r.spread > 0 ? nb.distance / r.spread : (nb.distance == 0 ? 0.0f : best);
      best = std::min(best, nov);
    }
    return best;
  }

  /// The prior for `cell` from the other epochs and contexts (their counts in the same cell), then the
  /// posterior with this epoch's counts, and its lower credible bound.
  Posterior best_posterior(const Pool* pool, std::size_t cell) const {
    Posterior best = posterior(pool, cell, cell);
    if (settings_.pool_lower_bands)
      for (std::size_t first = cell - cell % bands(); first < cell; ++first) {
        const Posterior q = posterior(pool, first, cell);
        if (q.lower > best.lower) best = q;
      }
    return best;
  }
  static Cell sum(const Pool& p, std::size_t first, std::size_t last) {
    Cell c;
    for (std::size_t i = first; i <= last; ++i) c.n += p.cells[i].n, c.right += p.cells[i].right;
    return c;
  }
  Posterior posterior(const Pool* pool, std::size_t first, std::size_t last) const {
    double n_other = 0, r_other = 0;
    std::vector<Cell> others;
    for (const Pool& p : pools_) {
      const Cell c = sum(p, first, last);
      if (&p == pool || c.n == 0) continue;
      others.push_back(c);
      n_other += c.n;
      r_other += c.right;
    }
    Posterior q;
    double kappa = 0, m = 0.5;
    if (!others.empty()) {
      m = (r_other + 1) / (n_other + 2);
      // one other context says nothing of how contexts differ: it lends half as much
      kappa = std::min(others.size() >= 2 ? settings_.prior_strength : 0.5 * settings_.prior_strength, n_other);
      if (others.size() >= 2) {  // method of moments: the spread of the rates between contexts beyond chance
        double s2 = 0;
        for (const Cell& c : others) s2 += c.n * (c.right / c.n - m) * (c.right / c.n - m);
        s2 /= n_other;
        const double chance = m * (1 - m) * static_cast<double>(others.size()) / n_other;
        const double between = s2 - chance;
        if (between > 0) kappa = std::min(kappa, std::max(0.0, m * (1 - m) / between - 1));
      }
    }
    const Cell own = pool ? sum(*pool, first, last) : Cell{};
    q.n = own.n;
    q.borrowed = kappa;
    q.a = 1 + kappa * m + own.right;
    q.b = 1 + kappa * (1 - m) + (own.n - own.right);
    q.lower = beta_quantile(1 - settings_.credibility, q.a, q.b);
    return q;
  }

  double exploration(const Pool* pool) const {
    const double s = settings_.exploration_share;
    if (!pool || !std::isfinite(settings_.alarm_threshold)) return s;
    return s + (1 - s) * std::min(1.0, pool->detector / settings_.alarm_threshold);
  }

  /// One step of the CUSUM with the cell's measured error p0 (at least alarm_error / 10, so that one wrong
  /// probe alone never raises the alarm) against p1 = max(alarm_error, 2 p0); true when the detector is above
  /// zero after it.
  bool update_detector(Pool& pool, std::size_t cell, bool right) {
    const double p0 = std::clamp(pool.estimates[cell].mean_error(), settings_.alarm_error / 10, 0.5);
    const double p1 = std::min(0.999, std::max(settings_.alarm_error, 2 * p0));
    pool.detector = std::max(0.0, pool.detector + (right ? std::log((1 - p1) / (1 - p0)) : std::log(p1 / p0)));
    return pool.detector > 0;
  }

  /// The detector raised its alarm in pool `pi`: the evidence since it last stood at zero moves to a new epoch
  /// of the same context, which is the context's current one from now on; the old epoch is another context.
  void new_epoch(std::size_t pi) {
    Pool fresh = fresh_pool(pools_[pi].key);
    const std::size_t ni = pools_.size();
    for (const Item& it : pools_[pi].run) {
      pools_[pi].cells[it.cell].n -= 1;
      pools_[pi].cells[it.cell].right -= it.right;
      --pools_[pi].evidence;
      fresh.cells[it.cell].n += 1;
      fresh.cells[it.cell].right += it.right;
      ++fresh.evidence;
      if (it.record) {
        pools_[pi].records.erase(*it.record);
        fresh.records.insert(*it.record);
        if (auto c = counted_.find(*it.record); c != counted_.end()) c->second.pool = ni;
      }
    }
    pools_[pi].run.clear();
    pools_[pi].detector = 0;
    current_[pools_[pi].key] = ni;
    pools_.push_back(std::move(fresh));
  }

  static const Settings& validated(const Settings& s) {
    const char* where = "MeasuredReliability";
    for (std::size_t i = 0; i < s.confidence_edges.size(); ++i)
      FEELER_CHECK(s.confidence_edges[i] > 0 && s.confidence_edges[i] < 1 &&
                       (i == 0 || s.confidence_edges[i] > s.confidence_edges[i - 1]),
                   where, "confidence_edges must be strictly ascending, each in (0, 1)");
    const auto in01 = [](double x) { return x > 0 && x < 1; };
    FEELER_CHECK(in01(s.target_traversable) && in01(s.target_not_traversable), where,
                 "target_traversable and target_not_traversable must be in (0, 1)");
    FEELER_CHECK(s.credibility >= 0.5 && s.credibility < 1, where, "credibility must be in [0.5, 1)");
    FEELER_CHECK(std::isfinite(s.prior_strength) && s.prior_strength >= 0, where,
                 "prior_strength must be finite and >= 0");
    FEELER_CHECK(!std::isnan(s.max_context_novelty) && s.max_context_novelty > 0, where,
                 "max_context_novelty must be > 0 (infinity: never novel)");
    FEELER_CHECK(s.exploration_share >= 0 && s.exploration_share <= 1, where, "exploration_share must be in [0, 1]");
    FEELER_CHECK(in01(s.alarm_error), where, "alarm_error must be in (0, 1)");
    FEELER_CHECK(!std::isnan(s.alarm_threshold) && s.alarm_threshold > 0, where,
                 "alarm_threshold must be > 0 (infinity: never detect a change)");
    return s;
  }

  Settings settings_;
  std::vector<Pool> pools_;                    // every epoch of every context, in the order they began
  std::map<ContextKey, std::size_t> current_;  // each context's current epoch
  std::unordered_map<RecordId, Counted> counted_;
};

}  // namespace feeler
