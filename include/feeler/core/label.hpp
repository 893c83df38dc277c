// The traversability label a probe produces and the memory recalls (paper II.A, II.D).
#pragma once

namespace feeler {

enum class Label : unsigned char {
  NotTraversable = 0,  ///< the antenna was blocked, or the robot got stuck
  Traversable = 1,     ///< every probe target was reached
  Unknown = 2,         ///< no evidence (an empty memory); never stored as a record's label
};

inline const char* to_string(Label l) {
  switch (l) {
    case Label::NotTraversable:
      return "not traversable";
    case Label::Traversable:
      return "traversable";
    case Label::Unknown:
      return "unknown";
  }
  return "invalid";
}

}  // namespace feeler
