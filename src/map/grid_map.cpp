#include "perceptive/map/grid_map.hpp"

#include <stdexcept>

namespace perceptive {

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

int cellsFor(double length_m, double resolution_m, const char* what) {
  if (!(std::isfinite(length_m) && length_m > 0.0)) {
    throw std::invalid_argument(std::string("GridMap: ") + what + " must be finite and > 0, got " +
                                std::to_string(length_m));
  }
  return std::max(1, static_cast<int>(std::lround(length_m / resolution_m)));
}
}  // namespace

GridMap::GridMap(double length_x_m, double length_y_m, double resolution_m, const std::vector<std::string>& layers,
                 const Eigen::Vector2d& center_W) {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw std::invalid_argument("GridMap: resolution must be finite and > 0, got " + std::to_string(resolution_m));
  }
  res_ = resolution_m;
  nx_ = cellsFor(length_x_m, res_, "length_x");
  ny_ = cellsFor(length_y_m, res_, "length_y");
  for (const std::string& name : layers) {
    if (layerIndex(name) >= 0) throw std::invalid_argument("GridMap: layer '" + name + "' given twice");
    addLayer(name);
  }
  const Eigen::Vector2d c = center_W.allFinite() ? center_W : Eigen::Vector2d::Zero();
  ox_ = static_cast<int>(std::lround(c.x() / res_ - 0.5 * nx_));
  oy_ = static_cast<int>(std::lround(c.y() / res_ - 0.5 * ny_));
  updateStorageOrigin();
}

int GridMap::addLayer(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("GridMap: a layer needs a name");
  const int existing = layerIndex(name);
  if (existing >= 0) return existing;
  names_.push_back(name);
  layers_.emplace_back(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), kNaN);
  const int id = static_cast<int>(names_.size()) - 1;
  if (name == elevation_name_) elevation_ = id;
  static const char* kNormals[3] = {"normal_x", "normal_y", "normal_z"};
  for (int k = 0; k < 3; ++k) {
    if (name == kNormals[k]) normal_[k] = id;
  }
  return id;
}

int GridMap::layerIndex(const std::string& name) const noexcept {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void GridMap::setElevationLayer(const std::string& name) {
  elevation_name_ = name;
  elevation_ = layerIndex(name);
}

Eigen::Vector2d GridMap::center() const noexcept {
  return Eigen::Vector2d((ox_ + 0.5 * nx_) * res_, (oy_ + 0.5 * ny_) * res_);
}

void GridMap::fill(int layer, float value) noexcept { std::fill(layers_[layer].begin(), layers_[layer].end(), value); }

void GridMap::clearAll() noexcept {
  for (auto& l : layers_) std::fill(l.begin(), l.end(), kNaN);
}

void GridMap::clearColumns(int gx_begin, int gx_end) noexcept {
  for (int gx = gx_begin; gx < gx_end; ++gx) {
    int sx = gx % nx_;
    if (sx < 0) sx += nx_;
    for (auto& l : layers_) {
      for (int sy = 0; sy < ny_; ++sy) l[static_cast<std::size_t>(sx + nx_ * sy)] = kNaN;
    }
  }
}

void GridMap::clearRows(int gy_begin, int gy_end) noexcept {
  for (int gy = gy_begin; gy < gy_end; ++gy) {
    int sy = gy % ny_;
    if (sy < 0) sy += ny_;
    for (auto& l : layers_) std::fill(l.begin() + nx_ * sy, l.begin() + nx_ * (sy + 1), kNaN);
  }
}

Eigen::Vector2i GridMap::moveTo(const Eigen::Vector2d& center_W) noexcept {
  if (!center_W.allFinite()) return Eigen::Vector2i::Zero();
  const double tx = std::round(center_W.x() / res_ - 0.5 * nx_), ty = std::round(center_W.y() / res_ - 0.5 * ny_);
  if (std::abs(tx) > 1e9 || std::abs(ty) > 1e9) return Eigen::Vector2i::Zero();
  const int new_ox = static_cast<int>(tx), new_oy = static_cast<int>(ty);
  const int dx = new_ox - ox_, dy = new_oy - oy_;
  if (dx == 0 && dy == 0) return Eigen::Vector2i::Zero();
  if (std::abs(dx) >= nx_ || std::abs(dy) >= ny_) {
    clearAll();  // nothing stays covered
  } else {
    // Columns that came into view (whole y range), then rows (whole x range; the corner overlap twice).
    if (dx > 0) clearColumns(ox_ + nx_, new_ox + nx_);
    if (dx < 0) clearColumns(new_ox, ox_);
    if (dy > 0) clearRows(oy_ + ny_, new_oy + ny_);
    if (dy < 0) clearRows(new_oy, oy_);
  }
  ox_ = new_ox;
  oy_ = new_oy;
  updateStorageOrigin();
  return Eigen::Vector2i(dx, dy);
}

bool GridMap::isValid(const Eigen::Vector2d& p_xy) const {
  GridIndex i;
  return index(p_xy, i) && std::isfinite(elevationAt(i));
}

double GridMap::height(const Eigen::Vector2d& p_xy) const {
  GridIndex i;
  if (!index(p_xy, i)) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(elevationAt(i));  // NaN if unknown
}

double GridMap::maxHeightAlongSegment(const Eigen::Vector2d& a_xy, const Eigen::Vector2d& b_xy) const {
  double h = -std::numeric_limits<double>::infinity();
  if (elevation_ < 0) return h;
  const float* e = layers_[elevation_].data();
  forEachOnLine(a_xy, b_xy, [&](const GridIndex& i) {
    const float v = e[storageIndex(i)];
    if (std::isfinite(v) && v > h) h = v;
  });
  return h;
}

Eigen::Vector3d GridMap::normal(const Eigen::Vector2d& p_xy) const {
  GridIndex i;
  if (!index(p_xy, i) || !std::isfinite(elevationAt(i))) return Eigen::Vector3d::Constant(std::nan(""));
  if (normal_[0] >= 0 && normal_[1] >= 0 && normal_[2] >= 0) {
    const Eigen::Vector3d n(at(normal_[0], i), at(normal_[1], i), at(normal_[2], i));
    if (n.allFinite() && n.norm() > 0.5 && n.z() > 0.0) return n.normalized();  // an upward normal only
  }
  // The minmod of the one-sided differences of the elevation (the slope limiter of TerrainLayers' normals:
  // exact on a plane, 0 across a step edge); one-sided at the border or next to unknown cells.
  const auto slope = [&](int dx, int dy) {
    const GridIndex lo{i.ix - dx, i.iy - dy}, hi{i.ix + dx, i.iy + dy};
    const double h0 = elevationAt(i);
    const double hl = contains(lo) ? elevationAt(lo) : std::nan("");
    const double hh = contains(hi) ? elevationAt(hi) : std::nan("");
    if (std::isfinite(hl) && std::isfinite(hh)) {
      const double fwd = (hh - h0) / res_, back = (h0 - hl) / res_;
      if (fwd * back <= 0.0) return 0.0;
      return std::abs(fwd) <= std::abs(back) ? fwd : back;
    }
    if (std::isfinite(hh)) return (hh - h0) / res_;
    if (std::isfinite(hl)) return (h0 - hl) / res_;
    return 0.0;
  };
  return Eigen::Vector3d(-slope(1, 0), -slope(0, 1), 1.0).normalized();
}

}  // namespace perceptive
