// The journal file itself: its one reader and its writer (paper II.D persistence; docs/journal.md).
#pragma once

#include "feeler/persistence/reader.hpp"
#include "feeler/persistence/writer.hpp"
