// Your own types through the library's conformance suites, as your own doctest binary would run them: the
// index (early_abandon_index.hpp) against an exact full sort on random, clustered, tied and wide data after
// removals and compaction, and the descriptor (silhouette_profile.hpp) on empty, NaN, far and absurd clouds,
// float against double, and an output of the wrong size.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <feeler/testing/descriptor_conformance.hpp>
#include <feeler/testing/index_conformance.hpp>

#include "early_abandon_index.hpp"
#include "silhouette_profile.hpp"

FEELER_INDEX_CONFORMANCE_TESTS(EarlyAbandonIndex)
FEELER_DESCRIPTOR_CONFORMANCE_TESTS(SilhouetteProfile)
