// expect: Region && [with R = Centre
// expect-clang: 'Region<Centre,
// A crop region answers "is this point inside?" (Region): one that only knows its centre is refused.
#include <feeler/cloud/filter.hpp>
struct Centre {
  feeler::Point3<float> centre = feeler::Point3<float>::Zero();
};
int main() { return static_cast<int>(feeler::crop(feeler::Cloud<float>{}, Centre{}).points.size()); }
