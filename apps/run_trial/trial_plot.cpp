#include "trial_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace perceptive::app {

namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kTerrainFill(200, 200, 200), kTerrainLine(90, 90, 90);
// BGR. Legs LF red, RF green, LH blue, RH orange; base dark grey.
const cv::Scalar kLeg[4] = {cv::Scalar(40, 40, 220), cv::Scalar(40, 160, 40), cv::Scalar(220, 90, 30),
                            cv::Scalar(0, 150, 240)};
const char* kLegName[4] = {"LF", "RF", "LH", "RH"};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // Widened by `frac` of the span (at least `min_span` wide in all).
  Range padded(double frac, double min_span) const {
    Range r = *this;
    if (!(r.hi >= r.lo)) r.lo = 0.0, r.hi = 1.0;
    const double span = std::max(r.hi - r.lo, min_span);
    const double mid = 0.5 * (r.lo + r.hi);
    r.lo = mid - 0.5 * span * (1.0 + 2.0 * frac);
    r.hi = mid + 0.5 * span * (1.0 + 2.0 * frac);
    return r;
  }
};

// A tick step of 1, 2 or 5 x 10^k giving about `target` ticks over the span.
double niceStep(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 0.5 * step ? 0.0 : v);
  return buf;
}

// One panel: data ranges mapped to a pixel rectangle, with frame, grid, ticks and labels.
class Axes {
 public:
  Axes(cv::Mat& img, cv::Rect area, Range x, Range y) : img_(img), a_(area), x_(x), y_(y) {}
  cv::Point map(double x, double y) const {
    const double u = (x - x_.lo) / (x_.hi - x_.lo), v = (y - y_.lo) / (y_.hi - y_.lo);
    return {a_.x + static_cast<int>(std::lround(u * a_.width)), a_.y + a_.height - static_cast<int>(std::lround(v * a_.height))};
  }
  void frame(const std::string& xlabel, const std::string& ylabel, const std::string& title) {
    const double sx = niceStep(x_.hi - x_.lo, 10), sy = niceStep(y_.hi - y_.lo, 6);
    for (double x = std::ceil(x_.lo / sx) * sx; x <= x_.hi + 1e-9 * sx; x += sx) {
      const cv::Point p = map(x, y_.lo);
      cv::line(img_, {p.x, a_.y}, {p.x, a_.y + a_.height}, kGrid, 1);
      cv::line(img_, p, {p.x, p.y + 5}, kBlack, 1);
      const std::string s = tickLabel(x, sx);
      const cv::Size ts = cv::getTextSize(s, kFont, 0.42, 1, nullptr);
      cv::putText(img_, s, {p.x - ts.width / 2, p.y + 20}, kFont, 0.42, kBlack, 1, cv::LINE_AA);
    }
    for (double y = std::ceil(y_.lo / sy) * sy; y <= y_.hi + 1e-9 * sy; y += sy) {
      const cv::Point p = map(x_.lo, y);
      cv::line(img_, {a_.x, p.y}, {a_.x + a_.width, p.y}, kGrid, 1);
      cv::line(img_, p, {p.x - 5, p.y}, kBlack, 1);
      const std::string s = tickLabel(y, sy);
      const cv::Size ts = cv::getTextSize(s, kFont, 0.42, 1, nullptr);
      cv::putText(img_, s, {p.x - 9 - ts.width, p.y + ts.height / 2}, kFont, 0.42, kBlack, 1, cv::LINE_AA);
    }
    cv::rectangle(img_, a_, kBlack, 1);
    const cv::Size xs = cv::getTextSize(xlabel, kFont, 0.5, 1, nullptr);
    cv::putText(img_, xlabel, {a_.x + a_.width / 2 - xs.width / 2, a_.y + a_.height + 42}, kFont, 0.5, kBlack, 1,
                cv::LINE_AA);
    cv::putText(img_, ylabel, {a_.x - 60, a_.y - 10}, kFont, 0.5, kBlack, 1, cv::LINE_AA);
    cv::putText(img_, title, {a_.x + 120, a_.y - 10}, kFont, 0.55, kBlack, 1, cv::LINE_AA);
  }
  // A polyline through the finite points (a NaN breaks it).
  void line(const std::vector<double>& xs, const std::vector<double>& ys, const cv::Scalar& c, int thickness = 2,
            bool dashed = false) {
    std::vector<cv::Point> run;
    const auto flush = [&] {
      if (run.size() >= 2) {
        if (!dashed) {
          cv::polylines(img_, run, false, c, thickness, cv::LINE_AA);
        } else {
          for (std::size_t i = 0; i + 1 < run.size(); i += 2) cv::line(img_, run[i], run[i + 1], c, thickness, cv::LINE_AA);
        }
      }
      run.clear();
    };
    for (std::size_t i = 0; i < xs.size() && i < ys.size(); ++i) {
      if (std::isfinite(xs[i]) && std::isfinite(ys[i])) {
        run.push_back(map(xs[i], ys[i]));
      } else {
        flush();
      }
    }
    flush();
  }
  // Fills below the polyline down to the bottom of the panel (terrain).
  void fillBelow(const std::vector<double>& xs, const std::vector<double>& ys, const cv::Scalar& c) {
    std::vector<cv::Point> poly;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      if (!std::isfinite(ys[i])) continue;
      if (poly.empty()) poly.push_back(map(xs[i], y_.lo));
      poly.push_back(map(xs[i], std::max(ys[i], y_.lo)));
    }
    if (poly.size() < 2) return;
    poly.push_back({poly.back().x, map(0.0, y_.lo).y});
    cv::fillPoly(img_, std::vector<std::vector<cv::Point>>{poly}, c, cv::LINE_AA);
  }
  void legendOnLeft() { legend_left_ = true; }
  void legend(int row, const std::string& text, const cv::Scalar& c, bool dashed = false) {
    const int x = legend_left_ ? a_.x + 20 : a_.x + a_.width - 190, y = a_.y + 20 + 20 * row;
    if (dashed) {
      cv::line(img_, {x, y - 4}, {x + 10, y - 4}, c, 2, cv::LINE_AA);
      cv::line(img_, {x + 18, y - 4}, {x + 28, y - 4}, c, 2, cv::LINE_AA);
    } else {
      cv::line(img_, {x, y - 4}, {x + 28, y - 4}, c, 2, cv::LINE_AA);
    }
    cv::putText(img_, text, {x + 36, y}, kFont, 0.45, kBlack, 1, cv::LINE_AA);
  }

 private:
  cv::Mat& img_;
  cv::Rect a_;
  Range x_, y_;
  bool legend_left_ = false;
};

const Json& need(const Json& j, const char* key) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(std::string("trial plot: the record has no \"") + key + "\"");
  return j.at(key);
}

double num(const Json& v) { return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

// Linear interpolation of (xs, ys) at x (xs increasing); NaN outside or on a NaN.
double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.size() < 2 || x < xs.front() || x > xs.back()) return std::numeric_limits<double>::quiet_NaN();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - xs.begin()), xs.size() - 1);
  const double u = (x - xs[i - 1]) / std::max(1e-12, xs[i] - xs[i - 1]);
  return ys[i - 1] + u * (ys[i] - ys[i - 1]);
}

}  // namespace

cv::Mat drawTrialPlot(const Json& record, const TrialPlotInfo& info) {
  const Json& t_j = need(record, "t_s");
  const Json& p_j = need(record, "p_WB");
  const Json& v_j = need(record, "v_WB");
  const Json& f_j = need(record, "p_WF");
  const Json& prof = need(record, "terrain_profile");
  const std::size_t n = t_j.size();
  if (n == 0 || p_j.size() != n || v_j.size() != n || f_j.size() != n) {
    throw std::runtime_error("trial plot: expected equally long t_s, p_WB, v_WB, p_WF with at least one sample, got " +
                             std::to_string(n) + ", " + std::to_string(p_j.size()) + ", " + std::to_string(v_j.size()) +
                             ", " + std::to_string(f_j.size()));
  }
  std::vector<double> t(n), x(n), z(n), speed(n), vx(n), above(n);
  std::array<std::vector<double>, 4> fx, fz;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = num(t_j[i]);
    x[i] = num(p_j[i][0]);
    z[i] = num(p_j[i][2]);
    vx[i] = num(v_j[i][0]);
    speed[i] = std::hypot(num(v_j[i][0]), num(v_j[i][1]));
    for (std::size_t leg = 0; leg < 4; ++leg) {
      fx[leg].push_back(num(f_j[i][leg][0]));
      fz[leg].push_back(num(f_j[i][leg][2]));
    }
  }
  std::vector<double> px, pz;
  for (std::size_t i = 0; i < need(prof, "x").size(); ++i) {
    px.push_back(num(prof.at("x")[i]));
    pz.push_back(i < need(prof, "z").size() ? num(prof.at("z")[i]) : std::numeric_limits<double>::quiet_NaN());
  }
  for (std::size_t i = 0; i < n; ++i) above[i] = z[i] - interp(px, pz, x[i]);

  cv::Mat img(info.height, info.width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, info.title, {20, 30}, kFont, 0.7, kBlack, 1, cv::LINE_AA);
  const int left = 90, right = 30, w = info.width - left - right;
  const int top = 80, gap = 95;
  const int h_a = (info.height - top - 2 * gap - 60) * 27 / 100, h_b = h_a;
  const int h_c = info.height - top - 2 * gap - 60 - h_a - h_b;
  Range tr;
  for (double v : t) tr.add(v);
  tr.lo = 0.0;
  if (!(tr.hi > tr.lo)) tr.hi = 1.0;

  {  // (a) torso height
    Range yr;
    for (std::size_t i = 0; i < n; ++i) yr.add(z[i]), yr.add(above[i]);
    Axes ax(img, {left, top, w, h_a}, tr, yr.padded(0.08, 0.1));
    ax.frame("time t [s]", "[m]", "(a) torso height: base z (W) and above the terrain below it");
    ax.line(t, z, cv::Scalar(160, 60, 20));
    ax.line(t, above, cv::Scalar(0, 140, 255));
    ax.legend(0, "base z", cv::Scalar(160, 60, 20));
    ax.legend(1, "above terrain", cv::Scalar(0, 140, 255));
  }
  {  // (b) horizontal velocity
    Range yr;
    for (std::size_t i = 0; i < n; ++i) yr.add(speed[i]), yr.add(vx[i]);
    yr.add(info.command_vx_mps);
    yr.add(0.0);
    Axes ax(img, {left, top + h_a + gap, w, h_b}, tr, yr.padded(0.08, 0.2));
    ax.frame("time t [s]", "[m/s]", "(b) horizontal base velocity");
    ax.legendOnLeft();
    ax.line(t, speed, cv::Scalar(160, 60, 20));
    ax.line(t, vx, cv::Scalar(60, 160, 60), 1);
    const std::vector<double> cmd(n, info.command_vx_mps);
    ax.line(t, cmd, kBlack, 1, true);
    ax.legend(0, "|v_xy|", cv::Scalar(160, 60, 20));
    ax.legend(1, "v_x", cv::Scalar(60, 160, 60));
    ax.legend(2, "command v_x", kBlack, true);
  }
  {  // (c) feet in x-z over the terrain profile
    Range xr, zr;
    for (std::size_t i = 0; i < px.size(); ++i) xr.add(px[i]), zr.add(pz[i]);
    for (std::size_t leg = 0; leg < 4; ++leg) {
      for (std::size_t i = 0; i < n; ++i) xr.add(fx[leg][i]), zr.add(fz[leg][i]);
    }
    for (std::size_t i = 0; i < n; ++i) zr.add(z[i]);
    const Range zp = zr.padded(0.05, 0.3);
    Axes ax(img, {left, top + h_a + h_b + 2 * gap, w, h_c}, xr.padded(0.0, 0.5), zp);
    ax.fillBelow(px, pz, kTerrainFill);
    ax.frame("x [m] (W)", "z [m]", "(c) foot trajectories in the x-z plane, terrain profile along the base path");
    ax.line(px, pz, kTerrainLine, 2);
    ax.line(x, z, cv::Scalar(80, 80, 80), 1);
    for (std::size_t leg = 0; leg < 4; ++leg) {
      ax.line(fx[leg], fz[leg], kLeg[leg], 1);
      ax.legend(static_cast<int>(leg), std::string("foot ") + kLegName[leg], kLeg[leg]);
    }
    ax.legend(4, "base", cv::Scalar(80, 80, 80));
    ax.legend(5, "terrain", kTerrainLine);
  }
  return img;
}

void writeTrialPlot(const std::string& path, const Json& record, const TrialPlotInfo& info) {
  const cv::Mat img = drawTrialPlot(record, info);
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("trial plot: cv::imwrite('" + path + "'): " + e.what());
  }
  if (!ok) throw std::runtime_error("trial plot: cv::imwrite('" + path + "') failed (extension .png? directory?)");
}

}  // namespace perceptive::app
