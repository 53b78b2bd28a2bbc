#include "render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace perceptive::maptool {

namespace {

constexpr int kMargin = 12, kTitle = 22, kBarGap = 12, kBarWidth = 18, kLabelBand = 64, kScaleBand = 34;
const cv::Vec3b kUnknown(150, 150, 150);
const cv::Scalar kText(20, 20, 20);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

int requireLayer(const GridMap& map, const std::string& name) {
  const int l = map.layerIndex(name);
  if (l < 0) throw std::invalid_argument("map_render: the map has no layer '" + name + "'");
  return l;
}

// The 256-entry BGR table of an OpenCV colour map.
cv::Mat colourTable(int colormap) {
  cv::Mat ramp(256, 1, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<unsigned char>(i) = static_cast<unsigned char>(i);
  cv::Mat out;
  cv::applyColorMap(ramp, out, colormap);
  return out;
}

std::string format(double v, const char* f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A metre scale bar (the largest of 1, 0.5, 0.2, 0.1 m not longer than half the panel) below the panel.
void drawScaleBar(cv::Mat& img, const RenderLayout& L, double resolution) {
  double len = 1.0;
  for (const double c : {1.0, 0.5, 0.2, 0.1, 0.05}) {
    len = c;
    if (c / resolution * L.px_per_cell <= 0.5 * L.panel.width) break;
  }
  const int px = static_cast<int>(std::lround(len / resolution * L.px_per_cell));
  const int y = L.panel.y + L.panel.height + 12, x0 = L.panel.x;
  cv::line(img, {x0, y}, {x0 + px, y}, kText, 2);
  cv::line(img, {x0, y - 5}, {x0, y + 5}, kText, 1);
  cv::line(img, {x0 + px, y - 5}, {x0 + px, y + 5}, kText, 1);
  cv::putText(img, format(len, "%g m"), {x0 + px + 6, y + 5}, kFont, 0.4, kText, 1, cv::LINE_AA);
}

}  // namespace

cv::Point RenderLayout::cellCentre(const GridIndex& i) const {
  return {panel.x + i.ix * px_per_cell + px_per_cell / 2, panel.y + (ny - 1 - i.iy) * px_per_cell + px_per_cell / 2};
}

cv::Point RenderLayout::pixelOf(const GridMap& map, const Eigen::Vector2d& p_W) const {
  const Eigen::Vector2d c = (p_W - map.corner()) / map.resolution() * px_per_cell;
  return {panel.x + static_cast<int>(std::lround(c.x())), panel.y + panel.height - static_cast<int>(std::lround(c.y()))};
}

int RenderLayout::barRow(double value) const {
  const double f = hi > lo ? std::clamp((value - lo) / (hi - lo), 0.0, 1.0) : 0.0;
  return bar.y + static_cast<int>(std::lround((1.0 - f) * (bar.height - 1)));
}

cv::Vec3b colourOf(double value, double lo, double hi, int colormap) {
  const double f = hi > lo ? std::clamp((value - lo) / (hi - lo), 0.0, 1.0) : 0.0;
  return colourTable(colormap).at<cv::Vec3b>(static_cast<int>(std::lround(255.0 * f)));
}

cv::Mat renderLayer(const GridMap& map, LayerKind kind, const RenderOptions& o, const std::string& layer,
                    RenderLayout* layout_out) {
  if (o.px_per_cell < 1) throw std::invalid_argument("map_render: px_per_cell must be >= 1");
  RenderLayout L;
  L.px_per_cell = o.px_per_cell;
  L.nx = map.sizeX();
  L.ny = map.sizeY();
  L.panel = cv::Rect(kMargin, kMargin + kTitle, L.nx * o.px_per_cell, L.ny * o.px_per_cell);
  const int width = L.panel.x + L.panel.width + kBarGap + kBarWidth + kLabelBand;
  const int height = L.panel.y + L.panel.height + kScaleBand + kMargin;
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));

  // Per-cell colours.
  cv::Mat cells(L.ny, L.nx, CV_8UC3, cv::Scalar(kUnknown[0], kUnknown[1], kUnknown[2]));
  std::string title;
  int colormap = o.elevation_colormap;
  if (kind == LayerKind::kNormal) {
    const int nx = requireLayer(map, "normal_x"), ny = requireLayer(map, "normal_y"), nz = requireLayer(map, "normal_z");
    for (int iy = 0; iy < L.ny; ++iy) {
      for (int ix = 0; ix < L.nx; ++ix) {
        const GridIndex i{ix, iy};
        const float a = map.at(nx, i), b = map.at(ny, i), c = map.at(nz, i);
        if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c)) continue;
        const auto u8 = [](double v) { return cv::saturate_cast<unsigned char>(std::lround(255.0 * v)); };
        cells.at<cv::Vec3b>(L.ny - 1 - iy, ix) = cv::Vec3b(u8(c), u8(0.5 * (b + 1.0)), u8(0.5 * (a + 1.0)));
      }
    }
    title = "normal (RGB = n_x, n_y, n_z)";
    L.bar = cv::Rect();
  } else {
    const int l = requireLayer(map, kind == LayerKind::kScore ? std::string("score") : layer);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int iy = 0; iy < L.ny; ++iy) {
      for (int ix = 0; ix < L.nx; ++ix) {
        const float v = map.at(l, {ix, iy});
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
      }
    }
    if (kind == LayerKind::kScore) {
      lo = 0.0;
      hi = 1.0;
      colormap = o.score_colormap;
      title = "foothold score s_f, eq. (5)";
    } else {
      if (o.fixed_range) {
        lo = o.range_lo;
        hi = o.range_hi;
      } else if (!(hi >= lo)) {
        lo = 0.0;  // no known cell
        hi = 1.0;
      }
      title = layer + " [m]";
    }
    L.lo = lo;
    L.hi = hi;
    const cv::Mat table = colourTable(colormap);
    const auto colour = [&](double v) {
      const double f = hi > lo ? std::clamp((v - lo) / (hi - lo), 0.0, 1.0) : 0.0;
      return table.at<cv::Vec3b>(static_cast<int>(std::lround(255.0 * f)));
    };
    for (int iy = 0; iy < L.ny; ++iy) {
      for (int ix = 0; ix < L.nx; ++ix) {
        const float v = map.at(l, {ix, iy});
        if (std::isfinite(v)) cells.at<cv::Vec3b>(L.ny - 1 - iy, ix) = colour(v);
      }
    }
    // The colour bar: one row per pixel, top = hi, with 5 labelled ticks.
    L.bar = cv::Rect(L.panel.x + L.panel.width + kBarGap, L.panel.y, kBarWidth, L.panel.height);
    for (int y = 0; y < L.bar.height; ++y) {
      const double v = hi - (hi - lo) * y / std::max(1, L.bar.height - 1);
      cv::line(img, {L.bar.x, L.bar.y + y}, {L.bar.x + L.bar.width - 1, L.bar.y + y},
               cv::Scalar(colour(v)[0], colour(v)[1], colour(v)[2]));
    }
    cv::rectangle(img, L.bar, kText, 1);
    for (int k = 0; k <= 4; ++k) {
      const double v = lo + (hi - lo) * k / 4.0;
      const int y = L.barRow(v);
      cv::line(img, {L.bar.x + L.bar.width, y}, {L.bar.x + L.bar.width + 4, y}, kText, 1);
      cv::putText(img, format(v, "%.3f"), {L.bar.x + L.bar.width + 6, y + 4}, kFont, 0.35, kText, 1, cv::LINE_AA);
    }
  }
  cv::Mat scaled;
  cv::resize(cells, scaled, L.panel.size(), 0, 0, cv::INTER_NEAREST);
  scaled.copyTo(img(L.panel));
  cv::rectangle(img, L.panel, kText, 1);

  if (kind == LayerKind::kNormal) {
    const int x = L.panel.x + L.panel.width + kBarGap;
    int y = L.panel.y + 10;
    for (const char* s : {"R: n_x", "G: n_y", "B: n_z", "flat:", "(128,128,", " 255)"}) {
      cv::putText(img, s, {x, y}, kFont, 0.35, kText, 1, cv::LINE_AA);
      y += 14;
    }
  }
  const Eigen::Vector2d c = map.center();
  cv::putText(img,
              title + format(map.resolution(), "  cell %.3f m") + format(c.x(), "  centre (%.2f, ") +
                  format(c.y(), "%.2f)"),
              {kMargin, kMargin + 12}, kFont, 0.4, kText, 1, cv::LINE_AA);
  drawScaleBar(img, L, map.resolution());
  for (const Eigen::Vector2d& f : o.footholds_W) {
    GridIndex i;
    if (!map.index(f, i)) continue;
    const cv::Point p = L.pixelOf(map, f);
    const int r = std::max(4, 3 * o.px_per_cell / 2);
    cv::circle(img, p, r + 1, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::circle(img, p, r, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    cv::circle(img, p, 1, cv::Scalar(0, 0, 0), -1);
  }
  if (layout_out != nullptr) *layout_out = L;
  return img;
}

void writePng(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the PNG (OpenCV imwrite failed)");
}

}  // namespace perceptive::maptool
