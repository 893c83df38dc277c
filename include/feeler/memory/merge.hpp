// Forwarding header, kept for one release: the merge moved to persistence/ (see docs/decisions.md "Folders").
#pragma once

#include "feeler/persistence/merge.hpp"
