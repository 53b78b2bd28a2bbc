// libFuzzer target (issue #15): elevation_mapper's node as it runs on the network, on the shipped
// config (mapping.yaml, foothold.yaml, the ANYmal C URDF). The input is a sequence of records
// [kind: 1 byte][length: 2 bytes][bytes]: kind 0 hands the bytes to receiveCloud (raw POINT_CLOUD buffer:
// fingerprint, bound on num_values before decoding, decode), kind 1 to receiveState (raw ROBOT_STATE), kind
// 2 runs mapLatest (body points from the state's kinematics, ElevationMapping::update,
// TerrainLayers::compute, gridMapToMessage, publish on memq://). Any record sequence must neither crash nor
// allocate without bound; the counters add up.
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "fuzz_check.hpp"
#include "mapper_node.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/model/robot_model.hpp"

namespace {

struct Setup {
  perceptive::MappingConfig mapping = perceptive::loadMappingConfig(perceptive::fuzz::configPath("mapping.yaml"));
  perceptive::FootholdConfig foothold = perceptive::loadFootholdConfig(perceptive::fuzz::configPath("foothold.yaml"));
  perceptive::RobotModel model =
      perceptive::RobotModel::fromUrdfFile(std::string(PERCEPTIVE_SOURCE_DIR) + "/models/anymal_c/anymal_c.urdf");
  lcm::LCM lcm{"memq://"};
  static constexpr std::int64_t kMaxPoints = 8192;  // the bound before decode (apps.yaml: 407040)
};

Setup& setup() {
  static Setup s;
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Setup& s = setup();
  // A fresh node per input (an unknown map), so that a crash reproduces from its input alone.
  perceptive::app::MapperNode node(s.lcm, s.mapping, s.foothold, s.model, Setup::kMaxPoints);
  std::size_t at = 0;
  while (at + 3 <= size) {
    const std::uint8_t kind = data[at] % 3;
    const std::size_t len = (static_cast<std::size_t>(data[at + 1]) << 8 | data[at + 2]) % (size - at - 2);
    const std::uint8_t* bytes = data + at + 3;
    const std::size_t n = std::min(len, size - at - 3);
    at += 3 + n;
    switch (kind) {
      case 0: node.receiveCloud(bytes, n); break;
      case 1: node.receiveState(bytes, n); break;
      default: (void)node.mapLatest(); break;
    }
  }
  (void)node.mapLatest();
  const perceptive::app::MapperCounters c = node.counters();
  FUZZ_CHECK(c.clouds_over_bound + c.clouds_decode_errors + c.map_updates <= c.clouds_received);
  FUZZ_CHECK(c.maps_published + c.publish_errors <= c.map_updates);
  return 0;
}
