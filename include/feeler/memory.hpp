// Umbrella header for the experience memory: records, metrics, indices, recall, evaluation (paper II.D). The
// journal and PersistentMemory are persistence/ ("feeler/persistence.hpp"), included here for one release so
// that code written against the old umbrella keeps compiling.
#pragma once

#include "feeler/memory/agent_memory.hpp"
#include "feeler/memory/brute_force_index.hpp"
#include "feeler/memory/evaluation.hpp"
#include "feeler/memory/event_time.hpp"
#include "feeler/memory/evidence.hpp"
#include "feeler/memory/index.hpp"
#include "feeler/memory/kdtree_index.hpp"
#include "feeler/memory/memory.hpp"
#include "feeler/memory/metric_concepts.hpp"
#include "feeler/memory/metrics.hpp"
#include "feeler/memory/recall.hpp"
#include "feeler/memory/record.hpp"
#include "feeler/memory/similarity.hpp"
#include "feeler/memory/store.hpp"
#include "feeler/memory/weight_tuning.hpp"
#include "feeler/persistence.hpp"
