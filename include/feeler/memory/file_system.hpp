// Forwarding header, kept for one release: the journal moved to persistence/ (see docs/decisions.md "Folders").
#pragma once

#include "feeler/persistence/file_system.hpp"
