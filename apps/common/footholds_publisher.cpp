#include "footholds_publisher.hpp"

#include <lcm/lcm.h>

#include "channels.hpp"

namespace perceptive::app {

FootholdsPublisher::FootholdsPublisher(lcm_t* lcm, const LocomotionController& controller,
                                       const FootholdSearchProvider* search)
    : lcm_(lcm),
      controller_(controller),
      search_(search),
      buffer_(static_cast<std::size_t>(perceptive_lcm::footholds_t().getEncodedSize())) {}

int FootholdsPublisher::encode(const perceptive_lcm::robot_state_t& state) noexcept {
  msg_.utime = state.utime;
  for (std::size_t i = 0; i < kNumLegs; ++i) {
    const Eigen::Vector3d& nominal = controller_.nominalFootholds()[i].p_W;
    const Eigen::Vector3d& used = controller_.footholds()[i];
    for (int k = 0; k < 3; ++k) {
      msg_.p_WF_nominal[i][k] = nominal[k];
      msg_.p_WF_optimal[i][k] = used[k];
    }
    msg_.search_duration_s[i] = 0.0;
    msg_.valid[i] = search_ != nullptr && search_->lastResult().legs[i].status == FootholdStatus::kOk;
  }
  return msg_.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
}

void FootholdsPublisher::afterTick(const perceptive_lcm::robot_state_t& state) noexcept {
  const int n = encode(state);
  if (n < 0 || lcm_publish(lcm_, lcm_channels::FOOTHOLDS, buffer_.data(), static_cast<unsigned>(n)) != 0) {
    ++errors_;
  } else {
    ++published_;
  }
}

}  // namespace perceptive::app
