#pragma once
/// \file
/// A strip of frames of a trial video for documents (run_trial --video-strip FILE.png): `count` frames
/// evenly spaced from the first to the last, read back with cv::VideoCapture, scaled to `tile_width` px
/// and laid out in rows of `per_row`.
#include <string>

namespace perceptive::app {

struct VideoStripOptions {
  int count = 6;         ///< frames, >= 1
  int per_row = 3;       ///< tiles per row, >= 1
  int tile_width = 320;  ///< [px], >= 16
};

/// Reads `video_path` and writes the strip to `png_path`. Returns the number of frames of the video.
/// \throws std::runtime_error if the video cannot be read, has no frame, or the PNG cannot be written.
int writeVideoStrip(const std::string& video_path, const std::string& png_path, const VideoStripOptions& options);

}  // namespace perceptive::app
