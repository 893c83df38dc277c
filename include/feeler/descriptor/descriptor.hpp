// The Descriptor concept: what the memory and the agent need from an object descriptor (paper II.C), so a
// user's own descriptor drops into the agent, the memory, the journal and feeler_evaluate.
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <vector>

#include "feeler/cloud/traits.hpp"
#include "feeler/core/check.hpp"
#include "feeler/core/execution.hpp"
#include "feeler/descriptor/descriptor_layout.hpp"

namespace feeler {

namespace detail {
template <class D, class E>
concept DescribesWith = requires(const D& d, const Cloud<float>& cf, const Cloud<double>& cd, std::span<float> out,
                                 const E& exec) {
  d.describe(cf, out, exec);
  d.describe(cd, out, exec);
};
template <class D>
concept DescriptorDeclaresItsExecution =
    (DeclaresExecution<D> && DescribesWith<D, Sequential> && DescribesWith<D, Threads>) || DeclaresNoExecution<D> ||
    (DeclaresNothingAboutExecution<D> && !DescribesWith<D, Sequential>);
}  // namespace detail

/// A Descriptor turns an object's points into a fixed number of finite floats:
///   - `d.layout()` states its name, version, dimension and named blocks (descriptor/descriptor_layout.hpp);
///   - `d.describe(cloud, out)` writes layout().dimension finite values into `out` for any PointCloud
///     (checked here with float and double clouds). The points are the object's, in the levelled ground
///     frame: camera axes (x right, y down, z forward) turned so that y is along gravity, the ground at
///     y = 0 below the points, so a point's height is -y. The agent supplies that frame. No points (or no
///     finite ones) must give a defined result, never NaN; the values must be the same for a cloud and its
///     float copy, and within |v| <= 1e15 (what a memory accepts). An `out` of another size than the
///     dimension is refused with InvalidArgument (FEELER_CHECK), never written past.
/// A descriptor that can run its loops under an execution policy (core/execution.hpp) declares
/// `static constexpr bool takes_execution = true;` and offers `d.describe(cloud, out, exec)` for Sequential and
/// Threads, with the same values for every policy; the agent then passes its own. Declared, the overload must
/// be there; one offered but not declared is refused too (say `takes_execution = false` to have it ignored).
/// const calls must be safe from several threads at once. LineHistogram, LocalGeometry and Concatenation
/// are the models; examples/extending/silhouette_profile.hpp writes one, and
/// feeler/testing/descriptor_conformance.hpp checks any descriptor against all of this in a doctest.
template <class D>
concept Descriptor = requires(const D& d, const Cloud<float>& cf, const Cloud<double>& cd, std::span<float> out) {
  { d.layout() } -> std::convertible_to<const DescriptorLayout&>;
  d.describe(cf, out);
  d.describe(cd, out);
  requires detail::DescriptorDeclaresItsExecution<D>;
};

/// Whether descriptor D is run under the caller's policy (D declares takes_execution = true).
template <Descriptor D>
inline constexpr bool descriptor_takes_execution_v = DeclaresExecution<D>;

/// `d`'s values for `cloud`, in a new vector.
template <Descriptor D, PointCloud C>
std::vector<float> describe(const D& d, const C& cloud) {
  std::vector<float> values(d.layout().dimension);
  d.describe(cloud, std::span<float>(values));
  return values;
}

namespace detail {
inline void check_output(std::span<float> out, std::size_t dimension, const char* where) {
  FEELER_CHECK(
      out.size() == dimension, where,
      "out holds " + std::to_string(out.size()) + " values, the descriptor writes " + std::to_string(dimension));
}
}  // namespace detail

}  // namespace feeler
