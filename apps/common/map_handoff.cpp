#include "map_handoff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lcm_bounds.hpp"

namespace perceptive::app {

void gridMapToMessage(const GridMap& map, const MapMessageSource& s, std::int64_t utime,
                      perceptive_lcm::elevation_map_t& msg) {
  const int nx = map.sizeX(), ny = map.sizeY();
  const Eigen::Vector2d c = map.center();
  msg.utime = utime;
  msg.center_x_W = c.x();
  msg.center_y_W = c.y();
  msg.resolution_m = map.resolution();
  msg.rows = nx;
  msg.cols = ny;
  msg.num_cells = nx * ny;
  const auto n = static_cast<std::size_t>(msg.num_cells);
  for (std::vector<float>* layer :
       {&msg.elevation, &msg.variance, &msg.score, &msg.normal_x, &msg.normal_y, &msg.normal_z}) {
    layer->resize(n);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float* elevation = map.data(s.elevation);
  const float* measured = map.data(s.measured);
  const float* variance = map.data(s.variance);
  const float* score = map.data(s.score);
  const float* n_x = map.data(s.normal_x);
  const float* n_y = map.data(s.normal_y);
  const float* n_z = map.data(s.normal_z);
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const int k = map.storageIndex(GridIndex{ix, iy});
      const auto out = static_cast<std::size_t>(ix) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(iy);
      const float h = elevation[k];
      if (!std::isfinite(h)) {
        msg.elevation[out] = msg.variance[out] = msg.score[out] = nan;
        msg.normal_x[out] = msg.normal_y[out] = msg.normal_z[out] = nan;
        continue;
      }
      msg.elevation[out] = h;
      msg.variance[out] = std::isfinite(measured[k]) ? variance[k] : s.inpainted_variance_m2;
      msg.score[out] = score[k];
      msg.normal_x[out] = n_x[k];
      msg.normal_y[out] = n_y[k];
      msg.normal_z[out] = n_z[k];
    }
  }
}

bool MessageMapLayers::resolve(const GridMap& map) noexcept {
  const std::vector<std::string>& names = messageMapLayers();
  int* out[6] = {&elevation, &variance, &score, &normal_x, &normal_y, &normal_z};
  for (std::size_t i = 0; i < names.size(); ++i) *out[i] = map.layerIndex(names[i]);
  return elevation >= 0 && variance >= 0 && score >= 0 && normal_x >= 0 && normal_y >= 0 && normal_z >= 0;
}

MapMessageSource MapMessageSource::ofMessageLayers(const GridMap& map) {
  MessageMapLayers l;
  l.resolve(map);
  MapMessageSource s;
  s.elevation = s.measured = l.elevation;
  s.variance = l.variance;
  s.score = l.score;
  s.normal_x = l.normal_x;
  s.normal_y = l.normal_y;
  s.normal_z = l.normal_z;
  return s;
}

MapFit messageToGridMap(const perceptive_lcm::elevation_map_t& msg, const MessageMapLayers& layers,
                        GridMap& map, std::uint64_t* sanitized_cells) noexcept {
  const int nx = map.sizeX(), ny = map.sizeY();
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  if (msg.rows != nx || msg.cols != ny || msg.num_cells != nx * ny) return MapFit::kWrongSize;
  for (const std::vector<float>* layer :
       {&msg.elevation, &msg.variance, &msg.score, &msg.normal_x, &msg.normal_y, &msg.normal_z}) {
    if (layer->size() != n) return MapFit::kWrongSize;
  }
  const double res = map.resolution();
  if (!(std::abs(msg.resolution_m - res) <= 1e-9 * res)) return MapFit::kWrongResolution;
  // The centre must be a lattice point of this map's geometry (corner cell (ox, oy): centre (ox + nx/2) r).
  const Eigen::Vector2d c(msg.center_x_W, msg.center_y_W);
  if (!c.allFinite()) return MapFit::kOffLattice;
  const double ox = std::round(c.x() / res - 0.5 * nx), oy = std::round(c.y() / res - 0.5 * ny);
  if (std::abs((ox + 0.5 * nx) * res - c.x()) > 1e-6 || std::abs((oy + 0.5 * ny) * res - c.y()) > 1e-6 ||
      std::abs(ox) > 1e9 || std::abs(oy) > 1e9) {
    return MapFit::kOffLattice;
  }
  map.moveTo(c);
  float* elevation = map.data(layers.elevation);
  float* variance = map.data(layers.variance);
  float* score = map.data(layers.score);
  float* n_x = map.data(layers.normal_x);
  float* n_y = map.data(layers.normal_y);
  float* n_z = map.data(layers.normal_z);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  std::uint64_t sanitized = 0;
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const int k = map.storageIndex(GridIndex{ix, iy});
      const auto in = static_cast<std::size_t>(ix) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(iy);
      const float h = msg.elevation[in], var = msg.variance[in];
      // Unknown (NaN: every layer NaN, elevation_map_t.lcm), or corrupt: an unknown cell here.
      const bool corrupt = !std::isnan(h) && (!(std::abs(h) <= kMaxAbsMapHeight_m) || !(std::isfinite(var) && var > 0.0f));
      if (std::isnan(h) || corrupt) {
        elevation[k] = variance[k] = score[k] = n_x[k] = n_y[k] = n_z[k] = kNaN;
        if (corrupt) ++sanitized;
        continue;
      }
      bool changed = false;
      float s = msg.score[in];
      if (!std::isfinite(s)) {
        s = 1.0f;
        changed = true;
      } else if (s < 0.0f || s > 1.0f) {
        s = std::clamp(s, 0.0f, 1.0f);
        changed = true;
      }
      float a = msg.normal_x[in], b = msg.normal_y[in], c = msg.normal_z[in];
      const double norm = std::sqrt(static_cast<double>(a) * a + static_cast<double>(b) * b + static_cast<double>(c) * c);
      if (!(norm >= 0.5 && norm <= 2.0 && c > 0.0f)) {  // NaN fails too
        if (!(std::isnan(a) && std::isnan(b) && std::isnan(c))) changed = true;
        a = b = c = kNaN;
      }
      elevation[k] = h;
      variance[k] = var;
      score[k] = s;
      n_x[k] = a;
      n_y[k] = b;
      n_z[k] = c;
      if (changed) ++sanitized;
    }
  }
  if (sanitized_cells != nullptr) *sanitized_cells += sanitized;
  return MapFit::kOk;
}

MapHandoff::MapHandoff(const GridConfig& grid)
    : rows_(0), cols_(0), buffer_(Slot{GridMap(grid, messageMapLayers()), -1}) {
  const GridMap prototype(grid, messageMapLayers());
  rows_ = prototype.sizeX();
  cols_ = prototype.sizeY();
  layers_.resolve(prototype);  // every slot is a copy of the same layer set
  const auto n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  staging_.rows = rows_;
  staging_.cols = cols_;
  staging_.num_cells = rows_ * cols_;
  for (std::vector<float>* layer : {&staging_.elevation, &staging_.variance, &staging_.score, &staging_.normal_x,
                                    &staging_.normal_y, &staging_.normal_z}) {
    layer->assign(n, std::numeric_limits<float>::quiet_NaN());
  }
  (void)perceptive_lcm::elevation_map_t::getHash();  // computes the cached fingerprint now, not on the wire path
}

bool MapHandoff::receive(const void* data, std::size_t size) noexcept {
  ++counters_.received;
  if (!fingerprintIs(data, size, perceptive_lcm::elevation_map_t::getHash())) {
    ++counters_.decode_errors;
    return false;
  }
  switch (checkElevationMap(data, size, rows_, cols_)) {
    case BoundCheck::kOk:
      break;
    case BoundCheck::kTruncated:
      ++counters_.decode_errors;
      return false;
    case BoundCheck::kOverBound:
      ++counters_.rejected_size;
      return false;
  }
  // Same size as the staging message: decoding resizes its vectors to the size they have (no allocation).
  if (staging_.decode(data, 0, static_cast<int>(size)) < 0) {
    ++counters_.decode_errors;
    staged_ = false;
    return false;
  }
  staged_ = true;
  ++counters_.staged;
  return true;
}

bool MapHandoff::handOver() noexcept {
  if (!staged_) return false;
  Slot& slot = buffer_.writeSlot();
  if (messageToGridMap(staging_, layers_, slot.map, &counters_.cells_sanitized) != MapFit::kOk) {
    ++counters_.rejected_geometry;
    staged_ = false;
    return false;
  }
  slot.utime = staging_.utime;
  buffer_.publish();
  handed_utime_ = staging_.utime;
  staged_ = false;
  ++counters_.handed_over;
  return true;
}

const Terrain* MapHandoff::acquire() noexcept {
  ++acquires_;
  const Slot* slot = buffer_.latest();
  acquired_utime_ = slot != nullptr ? slot->utime : -1;
  return slot != nullptr ? &slot->map : nullptr;
}

}  // namespace perceptive::app
