// Positive control for the compile-fail harness: a real cloud compiles.
#include <feeler/cloud/traits.hpp>
int main() {
  feeler::Cloud<float> cloud{{1.0f, 2.0f, 3.0f}};
  return static_cast<int>(feeler::size(cloud)) - 1;
}
