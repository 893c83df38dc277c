// Shared by the teaching lessons: a check that prints what went wrong, so each lesson is also a test.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace lesson {

/// A lesson states what the student should see; if the library disagrees, say so loudly and stop.
inline void expect(bool ok, const char* what) {
  if (ok) return;
  std::printf("LESSON FAILED: %s\n", what);
  std::exit(1);
}

}  // namespace lesson
