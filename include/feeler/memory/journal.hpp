// Forwarding header, kept for one release: the journal moved to persistence/ (see docs/decisions.md "Folders").
#pragma once

#include "feeler/persistence/event.hpp"
#include "feeler/persistence/format.hpp"
#include "feeler/persistence/reader.hpp"
#include "feeler/persistence/writer.hpp"
