#pragma once
/// \file
/// Fig. 5-style plots of a trial (run_trial --plot FILE.png), drawn with OpenCV: (a) torso height and
/// height above the terrain over time, (b) horizontal base velocity over time with the command, (c) the
/// four foot trajectories and the base in the x–z plane over the terrain profile along the base path.
/// Input: the time series of `sim_anymal --record` (trial_recorder.hpp).
#include <string>

#include <opencv2/core.hpp>

#include "json_file.hpp"

namespace perceptive::app {

struct TrialPlotInfo {
  std::string title;               ///< first line, e.g. "step_up  perceptive trot  goal"
  double command_vx_mps = 0.0;     ///< drawn as a dashed line in (b)
  int width = 1200;                ///< [px]
  int height = 1100;               ///< [px]
};

/// Draws the plots (BGR, info.width x info.height).
/// \throws std::runtime_error if `record` lacks "t_s", "p_WB", "v_WB", "p_WF" or "terrain_profile", or
///   holds no sample.
cv::Mat drawTrialPlot(const Json& record, const TrialPlotInfo& info);

/// drawTrialPlot + cv::imwrite (PNG from the extension). \throws std::runtime_error also if writing fails.
void writeTrialPlot(const std::string& path, const Json& record, const TrialPlotInfo& info);

}  // namespace perceptive::app
