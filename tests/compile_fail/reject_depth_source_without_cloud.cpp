// expect: DepthSource && [with D = DepthImage]
// expect-clang: 'DepthImage' does not satisfy 'DepthSource'
// The calibrator reads point clouds from the camera (DepthSource): a source returning a raw depth image is
// refused.
#include <feeler/calibration/calibrator.hpp>
#include <vector>
struct DepthImage {
  std::vector<float> capture() { return {}; }
};
struct Still {
  feeler::MoveResult move_to(const feeler::JointTarget&) { return feeler::MoveResult::reached(); }
};
int main() {
  feeler::Calibrator<float> calibrator;
  Still driver;
  DepthImage camera;
  return calibrator.calibrate(driver, camera, feeler::AntennaKinematics{}).ok() ? 0 : 1;
}
