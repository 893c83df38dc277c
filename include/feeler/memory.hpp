// Umbrella header for the experience memory: records, metrics, indices, recall, evaluation, persistence (paper II.D).
#pragma once

#include "feeler/memory/brute_force_index.hpp"
#include "feeler/memory/evaluation.hpp"
#include "feeler/memory/index.hpp"
#include "feeler/memory/journal.hpp"
#include "feeler/memory/journal_error.hpp"
#include "feeler/memory/journal_v1.hpp"
#include "feeler/memory/kdtree_index.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/persistent_memory.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/memory/similarity.hpp"
#include "feeler/memory/store.hpp"
#include "feeler/memory/weight_tuning.hpp"
