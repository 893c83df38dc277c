// What the descriptor (paper II.C) did with each input point: used, skipped as non-finite, or clipped.
#pragma once

#include <cstddef>

namespace feeler {

/// input == used + non_finite + outside_window.
struct DescriptorCounts {
  std::size_t input = 0;
  std::size_t used = 0;            ///< binned into the grid
  std::size_t non_finite = 0;      ///< NaN or Inf in x, y or z (sensor invalid pixels), skipped
  std::size_t outside_window = 0;  ///< finite but outside the grid window (only a fixed window clips)
};

}  // namespace feeler
