#include "depth_camera.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "perceptive/common/errors.hpp"

namespace perceptive::sim {

namespace {

void requireRange(bool ok, const char* name, const char* expected, double value) {
  if (!ok) {
    std::ostringstream got;
    got << value;
    throw ConfigError(std::string("depth camera: parameter '") + name + "': expected " + expected +
                      ", got " + got.str());
  }
}

}  // namespace

DepthCamera::DepthCamera(const mjModel& m, const SceneIndex& index, const DepthCameraConfig& config)
    : m_(m), index_(index), config_(config), rng_(config.seed) {
  const DepthCameraConfig& c = config_;
  requireRange(c.width >= 1 && c.width <= 848, "width", "an integer in [1, 848]", c.width);
  requireRange(c.height >= 1 && c.height <= 480, "height", "an integer in [1, 480]", c.height);
  requireRange(c.hfov_deg > 0.0 && c.hfov_deg < 180.0, "hfov_deg", "a value in (0, 180)", c.hfov_deg);
  requireRange(c.vfov_deg > 0.0 && c.vfov_deg < 180.0, "vfov_deg", "a value in (0, 180)", c.vfov_deg);
  requireRange(c.min_range_m >= 0.0, "min_range_m", "a value >= 0", c.min_range_m);
  requireRange(c.max_range_m > c.min_range_m, "max_range_m", "a value > min_range_m", c.max_range_m);
  requireRange(c.noise_a_m >= 0.0, "noise_a_m", "a value >= 0", c.noise_a_m);
  requireRange(c.noise_b_per_m >= 0.0, "noise_b_per_m", "a value >= 0", c.noise_b_per_m);
  requireRange(c.dropout_probability >= 0.0 && c.dropout_probability <= 1.0, "dropout_probability",
               "a value in [0, 1]", c.dropout_probability);
  requireRange(c.rate_hz > 0.0, "rate_hz", "a value > 0", c.rate_hz);

  const double deg = M_PI / 180.0;
  const double fx = 0.5 * c.width / std::tan(0.5 * c.hfov_deg * deg);
  const double fy = 0.5 * c.height / std::tan(0.5 * c.vfov_deg * deg);
  rays_S_.reserve(static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height));
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      rays_S_.emplace_back((u + 0.5 - 0.5 * c.width) / fx, (v + 0.5 - 0.5 * c.height) / fy, 1.0);
    }
  }
}

void DepthCamera::sensorPose(const mjData& d, Eigen::Vector3d& p_WS, Eigen::Matrix3d& R_WS) const {
  const int s = index_.camera_site;
  p_WS = Eigen::Map<const Eigen::Vector3d>(d.site_xpos + 3 * s);
  // MuJoCo stores xmat row-major.
  const Eigen::Matrix3d R_WC = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.site_xmat + 9 * s);
  R_WS.col(0) = R_WC.col(0);
  R_WS.col(1) = -R_WC.col(1);
  R_WS.col(2) = -R_WC.col(2);
}

void DepthCamera::capture(const mjData& d, DepthFrame& out) {
  Eigen::Matrix3d R_WS;
  sensorPose(d, out.p_WS, R_WS);
  out.q_WS = Eigen::Quaterniond(R_WS).normalized();
  out.points.clear();
  out.points.reserve(rays_S_.size());
  out.num_hits = 0;
  out.num_dropped = 0;
  out.num_out_of_range = 0;

  const double p[3] = {out.p_WS.x(), out.p_WS.y(), out.p_WS.z()};
  for (const Eigen::Vector3d& d_S : rays_S_) {
    const Eigen::Vector3d d_W = R_WS * d_S;
    const double vec[3] = {d_W.x(), d_W.y(), d_W.z()};
    // d_S has unit z, so the ray parameter is the depth along the optical axis.
    const double z = castRay(m_, d, index_.camera_geoms, p, vec);
    if (z < 0.0) continue;
    ++out.num_hits;
    if (uniform_(rng_) < config_.dropout_probability) {
      ++out.num_dropped;
      continue;
    }
    const double z_measured = z + noiseSigma(z) * normal_(rng_);
    if (z_measured < config_.min_range_m || z_measured > config_.max_range_m) {
      ++out.num_out_of_range;
      continue;
    }
    out.points.push_back((d_S * z_measured).cast<float>());
  }
}

}  // namespace perceptive::sim
