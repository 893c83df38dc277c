// Forwarding header, kept for one release: the CRC moved to persistence/crc32.hpp (feeler::crc32).
#pragma once

#include "feeler/persistence/crc32.hpp"

namespace feeler::detail {
using ::feeler::crc32;
}  // namespace feeler::detail
