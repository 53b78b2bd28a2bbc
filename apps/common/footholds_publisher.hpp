#pragma once
/// \file
/// Debug output of the perceptive_controller: the footholds of every tick on PERCEPTIVE_FOOTHOLDS
/// (perceptive_lcm::footholds_t), for the simulator's video (footholds drawn as markers) and for LCM logs.
/// Off unless asked for (`perceptive_controller --publish-footholds on`; run_trial turns it on with
/// --video and --lcm-log). Runs after each control tick on the tick's thread; the encode buffer is sized
/// once, so a tick does not allocate for it (lcm_publish itself sends one UDP datagram).
#include <cstdint>
#include <vector>

#include <perceptive_lcm/footholds_t.hpp>

#include "controller_node.hpp"
#include "perceptive/control/locomotion_controller.hpp"
#include "perceptive/foothold/foothold_optimizer.hpp"

struct _lcm_t;

namespace perceptive::app {

/// Publishes footholds_t after every tick:
///   p_WF_nominal[i]  LocomotionController::nominalFootholds()[i].p_W (eq. (12)) [m]
///   p_WF_optimal[i]  LocomotionController::footholds()[i]: the foothold in use (a swinging leg's target,
///                    a stance leg's foothold) [m]
///   valid[i]         the batch search returned kOk for the leg on its last call (false without a search)
///   search_duration_s  0: the search is timed for all legs together (stats "foothold_search"), not per leg
class FootholdsPublisher final : public TickListener {
 public:
  /// `lcm` (getUnderlyingLCM()), `controller` and `search` (may be null) must outlive the publisher.
  FootholdsPublisher(_lcm_t* lcm, const LocomotionController& controller, const FootholdSearchProvider* search);
  /// encode() + lcm_publish on lcm_channels::FOOTHOLDS.
  void afterTick(const perceptive_lcm::robot_state_t& state) noexcept override;
  /// Fills the message from the controller (utime from `state`) and encodes it into the buffer sized at
  /// construction; returns the encoded size [bytes] (< 0 on an encode error). Never allocates.
  int encode(const perceptive_lcm::robot_state_t& state) noexcept;
  const std::vector<std::uint8_t>& buffer() const { return buffer_; }
  std::uint64_t published() const { return published_; }
  std::uint64_t errors() const { return errors_; }

 private:
  _lcm_t* lcm_;
  const LocomotionController& controller_;
  const FootholdSearchProvider* search_;
  perceptive_lcm::footholds_t msg_{};
  std::vector<std::uint8_t> buffer_;
  std::uint64_t published_ = 0;
  std::uint64_t errors_ = 0;
};

}  // namespace perceptive::app
