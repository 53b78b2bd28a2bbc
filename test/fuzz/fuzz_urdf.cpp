// libFuzzer target (issue #15): the URDF loader, RobotModel::fromUrdfString, on arbitrary text (seeded
// with the shipped ANYmal C URDF). It must return a model or throw ModelError naming the source; any other
// exception, a crash or a hang is a bug. A model it returns must give finite kinematics at the nominal
// configuration.
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>

#include "fuzz_check.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/model/robot_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const perceptive::RobotModel model = perceptive::RobotModel::fromUrdfString(text, "fuzz.urdf");
    perceptive::RobotData d(model);
    perceptive::forwardKinematics(model, d, model.neutralConfiguration());
    for (const auto& p : d.p_WF) FUZZ_CHECK(p.allFinite());
    FUZZ_CHECK(std::isfinite(model.totalMass()) && model.totalMass() > 0.0);
  } catch (const perceptive::ModelError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("fuzz.urdf", 0) == 0);  // the message names the source first
  }
  return 0;
}
