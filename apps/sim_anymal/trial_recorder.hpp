#pragma once
/// \file
/// A compact time series of a trial for plots (run_trial --plot, Fig. 5 of the paper): base position and
/// velocity, the four foot positions and contacts at a fixed rate of simulated time, and the terrain
/// profile under the base path (vertical rays through the terrain's collision geoms). Written as JSON by
/// `sim_anymal --record FILE`. Only reads the simulation.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "json_file.hpp"
#include "sim_runner.hpp"

namespace perceptive::sim {

/// One sample at time t [s]; frames W, SI units.
struct TrialSample {
  double t_s = 0.0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< base origin (ground truth, no drift) [m]
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();  ///< base linear velocity in W (free joint qvel) [m/s]
  std::array<Eigen::Vector3d, 4> p_WF{};           ///< foot sphere centres, LF, RF, LH, RH [m]
  std::array<bool, 4> contact{};                   ///< foot touches the terrain
};

/// A terrain point of the profile: (x, y) on the base path, z the terrain height there [m] (NaN: none).
struct ProfilePoint {
  double x = 0.0, y = 0.0, z = 0.0;
};

class TrialRecorder final : public RunObserver {
 public:
  /// rate_hz > 0: samples at the first states with t >= i / rate_hz. `expected_duration_s` reserves room.
  TrialRecorder(double rate_hz, double expected_duration_s);
  void onState(const SimCore& core, const DebugInputs& debug) override;

  const std::vector<TrialSample>& samples() const { return samples_; }
  /// Terrain heights every `step_m` along x from the smallest to the largest base (and foot) x of the
  /// samples, widened by `margin_m` on both sides; y of each point: the base y of the sample nearest in x.
  /// `core` gives the terrain (its current kinematics).
  std::vector<ProfilePoint> terrainProfile(const SimCore& core, double step_m = 0.01, double margin_m = 0.3) const;
  /// {"rate_hz", "t_s": [..], "p_WB": [[x,y,z]..], "v_WB": [[..]..], "p_WF": [[[x,y,z] x4]..],
  ///  "contact": [[b x4]..], "terrain_profile": {"x": [..], "y": [..], "z": [..] (null: no terrain)}}.
  app::Json toJson(const SimCore& core) const;

 private:
  double rate_hz_;
  std::int64_t next_ = 0;
  std::vector<TrialSample> samples_;
};

}  // namespace perceptive::sim
