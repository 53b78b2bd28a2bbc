// Links perceptive::model alone, the way a project that needs only kinematics and dynamics would: loads
// ANYmal C's URDF and checks its total mass and a foot position. Exits non-zero on any mismatch.
#include <perceptive/model/robot_model.hpp>

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string urdf = std::string(argv[1]) + "/models/anymal_c/anymal_c.urdf";
  const perceptive::RobotModel model = perceptive::RobotModel::fromUrdfFile(urdf);
  perceptive::RobotData data(model);
  perceptive::forwardKinematics(model, data, model.neutralConfiguration());
  const Eigen::Vector3d& p_LF = data.p_WF[perceptive::index(perceptive::Leg::LF)];
  std::printf("consumer_model: mass %.5f kg, LF foot at q = 0: (%.3f, %.3f, %.3f) m\n", model.totalMass(),
              p_LF.x(), p_LF.y(), p_LF.z());
  // models/anymal_c/README.md: total mass 52.13485 kg. With all joints at zero the legs hang straight
  // down, so the LF foot is ahead, left of and below the base origin.
  if (std::abs(model.totalMass() - 52.13485) > 1e-3) return 1;
  if (!(p_LF.x() > 0.2 && p_LF.y() > 0.1 && p_LF.z() < -0.3)) return 1;
  return 0;
}
