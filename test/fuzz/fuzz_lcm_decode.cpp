// libFuzzer target (issue #15): every LCM message type of apps/msgs decoded from arbitrary bytes, the
// way the receivers do it: the fixed-size types straight into a reused object, the two variable-length
// ones (point_cloud_t, elevation_map_t) only after the bound check of lcm_bounds.hpp that every receiver
// runs first (a count from the wire never sizes a vector unchecked). Property: a successful decode consumed
// exactly getEncodedSize() bytes, re-encoding gives that many bytes, and decoding those again gives the
// same encoding (bitwise: NaN payloads and all). The first input byte selects the type.
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/footholds_t.hpp>
#include <perceptive_lcm/gait_debug_t.hpp>
#include <perceptive_lcm/imu_t.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_check.hpp"
#include "lcm_bounds.hpp"

namespace {

namespace msgs = perceptive_lcm;
using perceptive::app::BoundCheck;

constexpr std::int64_t kMaxPoints = 4096;
constexpr std::int32_t kRows = 10, kCols = 8;

template <class Msg>
void roundTrip(const std::uint8_t* data, std::size_t size) {
  static Msg msg{};  // reused, as the receivers reuse theirs
  const int n = msg.decode(data, 0, static_cast<int>(size));
  if (n < 0) return;
  FUZZ_CHECK(static_cast<std::size_t>(n) <= size);
  FUZZ_CHECK(n == msg.getEncodedSize());
  std::vector<std::uint8_t> once(static_cast<std::size_t>(n));
  FUZZ_CHECK(msg.encode(once.data(), 0, n) == n);
  Msg again{};
  FUZZ_CHECK(again.decode(once.data(), 0, n) == n);
  std::vector<std::uint8_t> twice(static_cast<std::size_t>(n));
  FUZZ_CHECK(again.encode(twice.data(), 0, n) == n);
  FUZZ_CHECK(once == twice);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t* buf = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 7) {
    case 0: roundTrip<msgs::robot_state_t>(buf, n); break;
    case 1: roundTrip<msgs::joint_command_t>(buf, n); break;
    case 2: roundTrip<msgs::imu_t>(buf, n); break;
    case 3: roundTrip<msgs::footholds_t>(buf, n); break;
    case 4: roundTrip<msgs::gait_debug_t>(buf, n); break;
    case 5:
      if (perceptive::app::checkPointCloud(buf, n, kMaxPoints) == BoundCheck::kOk) roundTrip<msgs::point_cloud_t>(buf, n);
      break;
    default:
      if (perceptive::app::checkElevationMap(buf, n, kRows, kCols) == BoundCheck::kOk) {
        roundTrip<msgs::elevation_map_t>(buf, n);
      }
      break;
  }
  return 0;
}
