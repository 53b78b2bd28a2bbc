#pragma once
/// \file
/// Simulated depth camera like an Intel RealSense D435 on ANYmal C's torso site `depth_camera`, by ray
/// casting against the scene (castRay in scene.hpp: exact geometry).
///
/// Model (per pixel (u, v), u = 0..width-1 left to right, v = 0..height-1 top to bottom):
///   pinhole ray through the pixel centre in the optical frame S (x right, y down, z forward):
///     d_S = ((u + 0.5 - width/2) / fx, (v + 0.5 - height/2) / fy, 1),
///     fx = (width/2) / tan(hfov/2), fy = (height/2) / tan(vfov/2)   (87° x 58° by default);
///   true depth z = the ray parameter of the first hit (d_S has unit z), against every non-robot geom
///   and the four foot spheres (the robot's other shells are invisible; the mapper rejects foot points);
///   measured depth z' = z + σ(z)·n, n ~ N(0, 1), σ(z) = noise_a_m + noise_b_per_m · z²;
///   the pixel is dropped with probability dropout_probability, or if z' is outside
///   [min_range_m, max_range_m]; otherwise the point is p_SP = d_S · z' (it moves along its ray).
/// Random draws: one std::mt19937_64 seeded with `seed`; per hit pixel in row-major order one dropout
/// uniform draw, then one normal draw if kept. So a frame sequence is reproducible for a seed.
///
/// S relative to the MuJoCo camera / site frame C (x right, y up, looking along -z): R_CS = diag(1,-1,-1).
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "scene.hpp"

namespace perceptive::sim {

/// Depth camera parameters (defaults: D435-like at 424 x 240).
struct DepthCameraConfig {
  int width = 424;                   ///< pixels, in [1, 848]
  int height = 240;                  ///< pixels, in [1, 480]
  double hfov_deg = 87.0;            ///< horizontal field of view [deg], in (0, 180)
  double vfov_deg = 58.0;            ///< vertical field of view [deg], in (0, 180)
  double min_range_m = 0.3;          ///< minimum measured depth [m], >= 0
  double max_range_m = 3.0;          ///< maximum measured depth [m], > min_range_m
  double noise_a_m = 0.001;          ///< depth noise σ(z) = a + b z²: constant part [m], >= 0
  double noise_b_per_m = 0.002;      ///< quadratic part [1/m], >= 0
  double dropout_probability = 0.01; ///< probability a hit pixel returns nothing, in [0, 1]
  double rate_hz = 6.0;              ///< capture rate [Hz], > 0 (used by the runner)
  std::uint64_t seed = 1;            ///< RNG seed
};

/// One captured frame. Points are in the optical frame S; p_WP = p_WS + R_WS · p_SP.
struct DepthFrame {
  Eigen::Vector3d p_WS = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WS = Eigen::Quaterniond::Identity();
  std::vector<Eigen::Vector3f> points;  ///< kept points (capacity width·height, reserved once)
  int num_hits = 0;         ///< pixels whose ray hit a geom
  int num_dropped = 0;      ///< hit pixels removed by the random dropout
  int num_out_of_range = 0; ///< hit, not dropped, but measured depth outside [min, max]
};

/// Ray-casting depth camera. Construction reserves all buffers; capture() does not allocate.
class DepthCamera {
 public:
  /// `m` and `index` must outlive the camera.
  /// \throws ConfigError if a parameter is outside its documented range (message names the parameter,
  ///   the expected range and the value found).
  DepthCamera(const mjModel& m, const SceneIndex& index, const DepthCameraConfig& config);

  /// Captures a frame of the scene in the kinematic state of `d` (geom_xpos/xmat and site poses must be
  /// current, e.g. after mj_forward or mj_kinematics). Writes the sensor pose and the points into `out`.
  /// Never throws; no allocation once `out` has been used once (its buffers reserved width·height).
  void capture(const mjData& d, DepthFrame& out);

  /// Pose of S in W for the kinematic state of `d`: R_WS = R_WC · diag(1, -1, -1).
  void sensorPose(const mjData& d, Eigen::Vector3d& p_WS, Eigen::Matrix3d& R_WS) const;

  /// The depth noise standard deviation σ(z) = a + b z² [m] for true depth z [m].
  double noiseSigma(double z) const { return config_.noise_a_m + config_.noise_b_per_m * z * z; }

  const DepthCameraConfig& config() const { return config_; }

 private:
  const mjModel& m_;
  const SceneIndex& index_;
  DepthCameraConfig config_;
  std::vector<Eigen::Vector3d> rays_S_;  // (width·height) pixel rays in S, unit z, row-major
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace perceptive::sim
