// feeler/io.hpp alone reads a frame and views another buffer without a copy (StridedView).
#include <feeler/io.hpp>

int main() {
  const feeler::io::PcdData frame;  // what io::read_pcd returns
  const feeler::StridedView<float> view(frame.points.empty() ? nullptr : frame.points.front().data(),
                                        frame.points.size(), sizeof frame.points[0]);
  return int(feeler::size(view));
}
