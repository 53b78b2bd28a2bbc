#pragma once
/// \file
/// The elevation_mapper's LCM node (issue #11): POINT_CLOUD and ROBOT_STATE in, ELEVATION_MAP out.
///
/// LCM thread (the caller's, pumping lcm.handle*()): both channels are received as raw buffers.
///  * ROBOT_STATE is decoded (fixed size) into a ring of the last kStateRing states.
///  * POINT_CLOUD: the fingerprint and num_values (at its wire offset, lcm_bounds.hpp) are checked first;
///    a cloud over max_points is dropped before decoding (clouds_over_bound). Otherwise it is decoded
///    into the write slot of a triple buffer (common/latest_value.hpp) whose slots reserve max_points
///    points at construction, so decoding never allocates; the robot state with the cloud's capture
///    time (else the newest older one) goes into the same slot, and the slot is published. The LCM thread
///    never waits for the mapping thread.
/// Mapping thread: takes the latest slot (a cloud replaced before it was taken is counted in
/// clouds_superseded: latest cloud wins), computes the feet and knees in W from the state's base pose
/// and joint angles with the library's RobotModel (forwardKinematics), recentres the map on the base,
/// runs ElevationMapping::update (points near the feet and knees rejected, paper Sec. III) and
/// TerrainLayers::compute (in-painting, normals, eq. (5) score), and publishes elevation_map_t
/// (unwrapped, map_handoff.hpp) with utime = the cloud's capture time.
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include <semaphore.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "json_file.hpp"
#include "latency_stats.hpp"
#include "map_handoff.hpp"
#include "perceptive/common/latest_value.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/elevation_mapping.hpp"
#include "perceptive/map/terrain_layers.hpp"
#include "perceptive/model/robot_model.hpp"

namespace perceptive::app {

/// Feet then knees (LF, RF, LH, RH each) in W from a robot state: forwardKinematics on
/// q = [p_WB, quat_WB, joint angles]. The knee is the origin of the KFE body (the KFE joint). Also the
/// thigh and shank collision capsules in W.
class BodyPoints {
 public:
  static constexpr std::size_t kCount = 2 * kNumLegs;
  /// `model` must outlive this.
  explicit BodyPoints(const RobotModel& model);
  /// Computes the eight points. Never allocates or throws.
  const std::array<Eigen::Vector3d, kCount>& compute(const perceptive_lcm::robot_state_t& state) noexcept;
  const std::array<Eigen::Vector3d, kCount>& points() const noexcept { return p_W_; }
  /// The legs' thigh and shank collision capsules (LegGeometry, from the URDF) in W, as of the last
  /// compute(): LF, RF, LH, RH, each its thigh's then its shank's.
  const BodyCapsule* capsules() const noexcept { return capsules_.data(); }
  std::size_t numCapsules() const noexcept { return num_capsules_; }

 private:
  const RobotModel& model_;
  RobotData data_;
  Vector19d q_ = Vector19d::Zero();
  std::array<Eigen::Vector3d, kCount> p_W_{};
  std::array<BodyCapsule, kNumLegs * 2 * LegGeometry::kMaxShankCapsules> capsules_{};
  std::size_t num_capsules_ = 0;
};

/// What the node counted. The LCM-thread counters are atomics (read from any thread).
struct MapperCounters {
  std::uint64_t clouds_received = 0;       ///< POINT_CLOUD messages seen
  std::uint64_t clouds_over_bound = 0;     ///< dropped before decoding: num_values over the bound
  std::uint64_t clouds_decode_errors = 0;  ///< wrong type or truncated
  std::uint64_t clouds_superseded = 0;     ///< decoded, replaced by a newer one before mapping took it
  std::uint64_t map_updates = 0;           ///< clouds integrated (update + layers)
  std::uint64_t maps_published = 0;
  std::uint64_t publish_errors = 0;
  std::uint64_t states_received = 0;
  std::uint64_t state_exact = 0;  ///< clouds with the state of their capture time
  std::uint64_t state_older = 0;  ///< clouds with the newest older state (no exact one in the ring)
  std::uint64_t state_none = 0;   ///< clouds without a state: no body points rejected, map at the sensor
  // Drift compensation (Sec. III) over the updates: the estimated offsets (median scan - map) and the
  // shifts applied to the map, summed with sign (a ground-truth pose should give ~0).
  double drift_offset_abs_max_m = 0.0;
  double drift_offset_sum_m = 0.0;
  double drift_correction_sum_m = 0.0;
  std::uint64_t drift_rejected = 0;  ///< estimates not applied (too few common cells, or an outlier)
};

class MapperNode {
 public:
  static constexpr std::size_t kStateRing = 128;  ///< 0.32 s of states at 400 Hz

  /// References must outlive the node. max_points >= 1: the bound of point_cloud_t (config/apps.yaml).
  /// Allocates everything (three cloud slots of max_points points, the map, the layers, the message).
  MapperNode(lcm::LCM& lcm, const MappingConfig& mapping, const FootholdConfig& foothold, const RobotModel& model,
             std::int64_t max_points);
  ~MapperNode();
  MapperNode(const MapperNode&) = delete;
  MapperNode& operator=(const MapperNode&) = delete;

  /// Subscribes POINT_CLOUD and ROBOT_STATE and starts the mapping thread. Call once.
  void start();
  /// Stops the mapping thread (after the update in progress) and unsubscribes. Idempotent.
  void stop();

  /// LCM thread: one raw POINT_CLOUD / ROBOT_STATE buffer (public for the tests, which call them
  /// directly). Never allocate (after the first three clouds' fingerprint warm-up) or throw.
  void receiveCloud(const void* data, std::size_t size) noexcept;
  void receiveState(const void* data, std::size_t size) noexcept;

  /// Runs the mapping of the latest slot on the caller's thread if one is fresh (tests; the mapping
  /// thread calls it). Returns whether it mapped a cloud.
  bool mapLatest() noexcept;

  /// The counters so far; any thread, also while the mapping thread runs (each field is atomic on its own).
  MapperCounters counters() const;
  /// Update times (ElevationMapping::update + TerrainLayers::compute) and whole cycles (+ conversion and
  /// publish) [µs].
  const LatencyHistogram& updateTimes() const { return update_us_; }
  const LatencyHistogram& cycleTimes() const { return cycle_us_; }
  const GridMap& map() const { return mapping_.map(); }
  const perceptive_lcm::elevation_map_t& lastMessage() const { return out_; }
  /// The summary JSON: counters, map_update_ms / map_cycle_ms {p50, max} (null before any update),
  /// points {received, used, rejected_body, rejected_range, rejected_invalid, off_map} summed over updates,
  /// drift {offset_abs_max_m, offset_mean_m, correction_sum_m, rejected} (Sec. III drift compensation).
  /// After stop() (the histograms are the mapping thread's).
  Json summaryJson() const;

 private:
  struct CloudSlot {
    perceptive_lcm::point_cloud_t cloud;
    perceptive_lcm::robot_state_t state;
    bool have_state = false;
    std::uint64_t seq = 0;
  };
  static CloudSlot makeSlot(std::int64_t max_points);
  void run();

  lcm::LCM& lcm_;
  std::int64_t max_points_;
  ElevationMapping mapping_;
  TerrainLayers layers_;
  double center_ahead_m_ = 0.0;  // map centre ahead of the base (grid.center_ahead_m)
  BodyPoints body_;
  MapMessageSource source_;
  LatestValue<CloudSlot> clouds_;
  std::array<perceptive_lcm::robot_state_t, kStateRing> states_{};
  std::size_t state_count_ = 0;  // states stored (ring index = count mod kStateRing)
  perceptive_lcm::robot_state_t state_scratch_{};
  std::uint64_t cloud_seq_ = 0;
  std::uint64_t mapped_seq_ = 0;
  // Written by the mapping thread only, read by counters() from any thread (atomics, relaxed: ThreadSanitizer
  // found the plain counters read while the thread wrote them, issue #15).
  std::atomic<double> drift_offset_abs_max_m_{0.0}, drift_offset_sum_m_{0.0}, drift_correction_sum_m_{0.0};
  std::atomic<std::uint64_t> drift_rejected_{0};
  perceptive_lcm::elevation_map_t out_{};
  std::vector<std::uint8_t> out_buffer_;
  LatencyHistogram update_us_{50.0, 3.0e7};  // 50 µs bins up to 30 s (a Debug + ASan build takes ~4 s)
  LatencyHistogram cycle_us_{50.0, 3.0e7};
  std::atomic<std::uint64_t> clouds_received_{0}, clouds_over_bound_{0}, clouds_decode_errors_{0};
  std::atomic<std::uint64_t> states_received_{0}, state_exact_{0}, state_older_{0}, state_none_{0};
  std::atomic<std::uint64_t> clouds_superseded_{0}, map_updates_{0}, maps_published_{0}, publish_errors_{0};
  std::atomic<std::uint64_t> points_received_{0}, points_used_{0}, points_body_{0}, points_range_{0},
      points_invalid_{0}, points_off_map_{0};
  lcm::Subscription* cloud_sub_ = nullptr;
  lcm::Subscription* state_sub_ = nullptr;
  sem_t wake_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace perceptive::app
