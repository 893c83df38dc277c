// Umbrella header for the memory's persistence: the journal (format 3, its one reader, its writer and lock), the
// hybrid logical clock, replay, PersistentMemory, compaction, merging and migration (paper II.D).
#pragma once

#include "feeler/persistence/codec.hpp"
#include "feeler/persistence/compaction.hpp"
#include "feeler/persistence/crc32.hpp"
#include "feeler/persistence/event.hpp"
#include "feeler/persistence/file_system.hpp"
#include "feeler/persistence/format.hpp"
#include "feeler/persistence/hybrid_clock.hpp"
#include "feeler/persistence/journal.hpp"
#include "feeler/persistence/journal_error.hpp"
#include "feeler/persistence/merge.hpp"
#include "feeler/persistence/migration.hpp"
#include "feeler/persistence/persistent_memory.hpp"
#include "feeler/persistence/reader.hpp"
#include "feeler/persistence/replay.hpp"
#include "feeler/persistence/verdict.hpp"
#include "feeler/persistence/writer.hpp"
#include "feeler/persistence/writer_lock.hpp"
