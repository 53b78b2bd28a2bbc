#include "video_strip.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace perceptive::app {

int writeVideoStrip(const std::string& video_path, const std::string& png_path, const VideoStripOptions& o) {
  if (o.count < 1 || o.per_row < 1 || o.tile_width < 16) throw std::runtime_error("video strip: invalid options");
  // Frame counts in containers are estimates: read every frame once (trial videos are short).
  cv::VideoCapture cap(video_path);
  if (!cap.isOpened()) throw std::runtime_error("video strip: cv::VideoCapture cannot open '" + video_path + "'");
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (cap.read(f)) frames.push_back(f.clone());
  if (frames.empty()) throw std::runtime_error("video strip: '" + video_path + "' has no frame");
  const int n = static_cast<int>(frames.size());
  const int count = std::min(o.count, n);
  const int per_row = std::min(o.per_row, count);
  const int rows = (count + per_row - 1) / per_row;
  const int tile_h = static_cast<int>(std::lround(o.tile_width * static_cast<double>(frames[0].rows) / frames[0].cols));
  cv::Mat strip(rows * tile_h, per_row * o.tile_width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < count; ++i) {
    const int idx = count == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (n - 1) / (count - 1)));
    cv::Mat tile;
    cv::resize(frames[static_cast<std::size_t>(idx)], tile, cv::Size(o.tile_width, tile_h), 0, 0, cv::INTER_AREA);
    tile.copyTo(strip(cv::Rect((i % per_row) * o.tile_width, (i / per_row) * tile_h, o.tile_width, tile_h)));
  }
  if (!cv::imwrite(png_path, strip, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw std::runtime_error("video strip: cv::imwrite('" + png_path + "') failed");
  }
  return n;
}

}  // namespace perceptive::app
