#pragma once
/// \file
/// Offscreen video of a trial (sim_anymal --video FILE.mp4, run_trial --video): MuJoCo's renderer on a
/// headless EGL context (Mesa's surfaceless platform; see ../shared/notes/offscreen-rendering.md), a chase
/// camera that follows the base, optional markers for the controller's footholds (PERCEPTIVE_FOOTHOLDS)
/// and the received elevation map (PERCEPTIVE_ELEVATION_MAP) drawn as user geoms, encoded with OpenCV's
/// cv::VideoWriter (FFmpeg backend: H.264 'avc1' if available, else MPEG-4 'mp4v').
///
/// The recorder renders from its own copy of the model (its offscreen buffer sized to the video) and its
/// own mjData (qpos/qvel copied, mj_kinematics), so the simulation's data are only read: rendering costs
/// wall time, never changes the physics. Frames are taken at the first states with t >= i / fps
/// (simulated time). In lockstep it renders on the runner's thread (wall time only, the run stays
/// deterministic). With `threaded` (real time) a render thread at nice 19 owns the GL context and renders
/// from a snapshot (qpos, qvel, debug inputs) that onState hands over; a frame due while the thread is
/// still busy is skipped and the next rendered frame written in its place, so the file keeps its timeline.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim_runner.hpp"

namespace perceptive::sim {

struct VideoConfig {
  std::string path;            ///< output file (.mp4; .avi also works with 'mp4v'/'MJPG')
  int width = 640;             ///< [px], even
  int height = 480;            ///< [px], even
  double fps = 30.0;           ///< frames per second of simulated time (and of the file)
  bool footholds = true;       ///< draw the controller's footholds (if it publishes them)
  bool map = false;            ///< draw the received elevation map (one flat box per valid cell)
  double azimuth_deg = -60.0;  ///< chase camera: MuJoCo azimuth (view direction in the xy plane) [deg]
  double elevation_deg = -20.0;  ///< [deg], negative looks down
  double distance_m = 2.6;     ///< from the look-at point [m]
};

/// Timing of the recorder (wall clock).
struct VideoStats {
  int frames = 0;               ///< frames in the file
  int frames_rendered = 0;      ///< frames rendered (< frames when some were skipped)
  int frames_skipped = 0;       ///< real time: frames due while the render thread was busy
  double render_ms_mean = 0.0;  ///< scene update + render + read-back per frame
  double render_ms_max = 0.0;
  double encode_ms_mean = 0.0;  ///< colour conversion + cv::VideoWriter::write per frame
  std::string fourcc;           ///< codec used
};

class VideoRecorder final : public RunObserver {
 public:
  /// Creates the EGL context, the MuJoCo render context and opens the file.
  /// \throws ConfigError on a bad size or fps; std::runtime_error naming the failing call if EGL or GL
  ///   cannot be set up (e.g. "eglInitialize failed (0x3001): is libgl1-mesa-dri installed?") or if no
  ///   codec opens the file.
  VideoRecorder(const mjModel& model, const SceneIndex& index, const VideoConfig& config, bool threaded = false);
  ~VideoRecorder() override;
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  bool wantsFootholds() const override { return config_.footholds; }
  bool wantsMap() const override { return config_.map; }
  void onState(const SimCore& core, const DebugInputs& debug) override;
  /// Finishes the file (real time: renders the pending frame and stops the thread; also done by the
  /// destructor).
  void close();
  /// Read after close() in real time.
  const VideoStats& stats() const;

 private:
  struct Snapshot;
  struct Impl;
  VideoConfig config_;
  std::unique_ptr<Impl> impl_;
  std::int64_t next_ = 0;
  int skipped_ = 0;
};

/// {"path", "frames", "width", "height", "fps", "fourcc", "render_ms_mean", "render_ms_max",
/// "encode_ms_mean", "frames_rendered", "frames_skipped"}.
app::Json videoJson(const VideoConfig& config, const VideoStats& stats);

}  // namespace perceptive::sim
