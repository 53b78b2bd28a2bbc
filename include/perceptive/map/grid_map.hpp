#pragma once
/// \file
/// GridMap: the robot-centric, moving 2-D grid of float layers that holds the elevation map (paper
/// Sec. III and IV-B: 1.6 m × 1.6 m of 0.035 m cells around the robot), after the design of ANYbotics'
/// grid_map (circular buffer, named layers), and the Terrain the 400 Hz loop queries.
///
/// Geometry. The map's axes are the world's x and y (it translates with the robot, never rotates). Its
/// cells lie on a global lattice: global cell (gx, gy) covers x ∈ [gx·r, (gx + 1)·r), y ∈ [gy·r, (gy + 1)·r)
/// for resolution r. The map covers nx × ny consecutive global cells from its corner cell (ox, oy), so a
/// cell keeps its value while it stays covered, whatever the moves. Map indices (ix, iy), 0 ≤ ix < nx,
/// 0 ≤ iy < ny, count from the corner; storage is a circular buffer indexed by (gx mod nx, gy mod ny), so
/// moveTo() copies nothing: it shifts (ox, oy) and clears (NaN) the cells that came into view.
///
/// Layers are named float matrices (column-major, storage index sx + nx · sy); NaN means unknown. Set them
/// up once (addLayer allocates); hot loops take a layer's index once and then use at() / data() per cell,
/// never the name. The region iterators take any callable f(const GridIndex&) without allocating.
///
/// Terrain: the layer named by elevationLayer() (default "elevation") is the height; maxHeightAlongSegment
/// is the maximum over exactly the cells the closed segment passes through (supercover traversal);
/// normal() uses the layers "normal_x", "normal_y", "normal_z" where they exist and are finite, else the
/// elevation's differences along x and y, each the minmod of the forward and the backward one (exact on a
/// plane, 0 beside a step edge; one-sided at the border or next to an unknown cell), else (0, 0, 1). Every query is allocation free and never throws.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// A cell of the map: indices from the map's corner (0 ≤ ix < sizeX(), 0 ≤ iy < sizeY()).
struct GridIndex {
  int ix = 0;
  int iy = 0;
  bool operator==(const GridIndex& o) const { return ix == o.ix && iy == o.iy; }
  bool operator!=(const GridIndex& o) const { return !(*this == o); }
};

class GridMap final : public Terrain {
 public:
  /// A map of length_x_m × length_y_m (rounded to whole cells, at least one) with cells of resolution_m,
  /// centred (to the nearest lattice corner) at center_W, with the given layers, all unknown.
  /// \throws std::invalid_argument if a length or the resolution is not finite and > 0, or a layer name
  ///   repeats or is empty (set-up only).
  GridMap(double length_x_m, double length_y_m, double resolution_m, const std::vector<std::string>& layers,
          const Eigen::Vector2d& center_W = Eigen::Vector2d::Zero());
  /// The same with the size and resolution of config/mapping.yaml's `grid` section.
  GridMap(const GridConfig& grid, const std::vector<std::string>& layers,
          const Eigen::Vector2d& center_W = Eigen::Vector2d::Zero())
      : GridMap(grid.length_x_m, grid.length_y_m, grid.resolution_m, layers, center_W) {}

  // ---- set-up (allocates) ----
  /// Adds a layer (all unknown) and returns its index; an existing name returns its index unchanged.
  /// \throws std::invalid_argument on an empty name.
  int addLayer(const std::string& name);
  /// Index of the layer `name`, -1 if there is none.
  int layerIndex(const std::string& name) const noexcept;
  const std::vector<std::string>& layerNames() const noexcept { return names_; }
  /// The Terrain's height layer (default "elevation", which need not exist: then nothing is valid).
  void setElevationLayer(const std::string& name);
  const std::string& elevationLayer() const noexcept { return elevation_name_; }

  // ---- geometry ----
  int sizeX() const noexcept { return nx_; }
  int sizeY() const noexcept { return ny_; }
  double resolution() const noexcept { return res_; }
  double lengthX() const noexcept { return nx_ * res_; }
  double lengthY() const noexcept { return ny_ * res_; }
  /// Centre of the covered rectangle in W [m].
  Eigen::Vector2d center() const noexcept;
  /// Lower corner (minimum x and y) of the covered rectangle in W [m].
  Eigen::Vector2d corner() const noexcept { return Eigen::Vector2d(ox_ * res_, oy_ * res_); }
  /// Global lattice coordinates of the corner cell (for tests and for copying between maps).
  int cornerCellX() const noexcept { return ox_; }
  int cornerCellY() const noexcept { return oy_; }

  /// The cell holding p_W (x, y in W [m]); false (out untouched) if p_W is off the map or not finite.
  /// Cells are half-open: [x0, x0 + r) × [y0, y0 + r).
  bool index(const Eigen::Vector2d& p_W, GridIndex& out) const noexcept {
    if (!p_W.allFinite()) return false;
    const double fx = std::floor(p_W.x() / res_), fy = std::floor(p_W.y() / res_);
    // Compare in double first: far-away points must not overflow the int conversion.
    if (fx < ox_ || fy < oy_ || fx >= static_cast<double>(ox_) + nx_ || fy >= static_cast<double>(oy_) + ny_) {
      return false;
    }
    out.ix = static_cast<int>(fx) - ox_;
    out.iy = static_cast<int>(fy) - oy_;
    return true;
  }
  /// True if (ix, iy) lies on the map.
  bool contains(const GridIndex& i) const noexcept { return i.ix >= 0 && i.iy >= 0 && i.ix < nx_ && i.iy < ny_; }
  /// Centre of a cell in W [m] (also for indices off the map: the lattice continues).
  Eigen::Vector2d position(const GridIndex& i) const noexcept {
    return Eigen::Vector2d((ox_ + i.ix + 0.5) * res_, (oy_ + i.iy + 0.5) * res_);
  }
  /// Storage index of an on-map cell (for data()); precondition contains(i).
  int storageIndex(const GridIndex& i) const noexcept {
    int sx = sox_ + i.ix, sy = soy_ + i.iy;  // sox_ = ox_ mod nx_ in [0, nx_), and 0 <= ix < nx_
    if (sx >= nx_) sx -= nx_;
    if (sy >= ny_) sy -= ny_;
    return sx + nx_ * sy;
  }

  // ---- data ----
  /// Value of layer `layer` at an on-map cell (preconditions: valid layer index, contains(i)).
  float at(int layer, const GridIndex& i) const noexcept { return layers_[layer][storageIndex(i)]; }
  float& at(int layer, const GridIndex& i) noexcept { return layers_[layer][storageIndex(i)]; }
  /// Raw storage of a layer (nx · ny floats, circular: use storageIndex()).
  float* data(int layer) noexcept { return layers_[layer].data(); }
  const float* data(int layer) const noexcept { return layers_[layer].data(); }
  /// Sets every cell of a layer (NaN: unknown) / of all layers.
  void fill(int layer, float value) noexcept;
  void clearAll() noexcept;

  /// Moves the map so that its centre is the lattice point nearest to center_W (whole cells; the values of
  /// cells still covered are kept, the storage is not copied; cells that came into view are unknown in
  /// every layer). Returns the shift in cells (x, y). Allocation free.
  Eigen::Vector2i moveTo(const Eigen::Vector2d& center_W) noexcept;

  // ---- regions: f(const GridIndex&) for each on-map cell ----
  /// Cells whose centre lies in the closed disc (the foothold search space S_i of Sec. IV-B).
  template <typename F>
  void forEachInCircle(const Eigen::Vector2d& c_W, double radius_m, F&& f) const;
  /// Cells the closed segment a–b passes through (supercover: a segment through a cell corner visits the
  /// cells on both sides), from a to b; the part off the map is skipped. The maxima along a segment of
  /// eqs. (6), (10) and (13) iterate these.
  template <typename F>
  void forEachOnLine(const Eigen::Vector2d& a_W, const Eigen::Vector2d& b_W, F&& f) const;
  /// Cells of the rectangle [min_W, max_W] (closed, clipped to the map) whose area it intersects.
  template <typename F>
  void forEachInSubmap(const Eigen::Vector2d& min_W, const Eigen::Vector2d& max_W, F&& f) const;

  // ---- Terrain ----
  bool isValid(const Eigen::Vector2d& p_xy) const override;
  double height(const Eigen::Vector2d& p_xy) const override;
  double maxHeightAlongSegment(const Eigen::Vector2d& a_xy, const Eigen::Vector2d& b_xy) const override;
  Eigen::Vector3d normal(const Eigen::Vector2d& p_xy) const override;

 private:
  // Global lattice cell of a coordinate (floor(x / r)); callers check finiteness.
  // Global cell of coordinate x, clamped to +-1.1e9 cells (the map's corner stays within +-1e9, moveTo), so
  // that a far finite query (1e60 m: the fuzzer's) neither overflows the int nor the index differences.
  int cellOf(double x) const noexcept { return static_cast<int>(std::clamp(std::floor(x / res_), -1.1e9, 1.1e9)); }
  void clearColumns(int gx_begin, int gx_end) noexcept;  // global x cells [begin, end), all y
  void clearRows(int gy_begin, int gy_end) noexcept;     // global y cells [begin, end), all x
  float elevationAt(const GridIndex& i) const noexcept {
    return elevation_ >= 0 ? layers_[elevation_][storageIndex(i)] : std::numeric_limits<float>::quiet_NaN();
  }

  int nx_ = 1, ny_ = 1;
  double res_ = 0.035;
  int ox_ = 0, oy_ = 0;    // global lattice cell of the corner
  int sox_ = 0, soy_ = 0;  // their storage column / row: ox_ mod nx_, oy_ mod ny_ (kept with them)
  void updateStorageOrigin() noexcept {
    sox_ = ((ox_ % nx_) + nx_) % nx_;
    soy_ = ((oy_ % ny_) + ny_) % ny_;
  }
  std::vector<std::string> names_;
  std::vector<std::vector<float>> layers_;
  std::string elevation_name_ = "elevation";
  int elevation_ = -1;
  int normal_[3] = {-1, -1, -1};
};

// ---------------------------------------------------------------------------------------------------

template <typename F>
void GridMap::forEachInCircle(const Eigen::Vector2d& c_W, double radius_m, F&& f) const {
  if (!c_W.allFinite() || !(radius_m >= 0.0)) return;
  const double r2 = radius_m * radius_m;
  const int ix0 = std::max(0, cellOf(c_W.x() - radius_m) - ox_), ix1 = std::min(nx_ - 1, cellOf(c_W.x() + radius_m) - ox_);
  const int iy0 = std::max(0, cellOf(c_W.y() - radius_m) - oy_), iy1 = std::min(ny_ - 1, cellOf(c_W.y() + radius_m) - oy_);
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      const GridIndex i{ix, iy};
      if ((position(i) - c_W).squaredNorm() <= r2) f(i);
    }
  }
}

template <typename F>
void GridMap::forEachInSubmap(const Eigen::Vector2d& min_W, const Eigen::Vector2d& max_W, F&& f) const {
  if (!min_W.allFinite() || !max_W.allFinite() || (min_W.array() > max_W.array()).any()) return;
  const int ix0 = std::max(0, cellOf(min_W.x()) - ox_), ix1 = std::min(nx_ - 1, cellOf(max_W.x()) - ox_);
  const int iy0 = std::max(0, cellOf(min_W.y()) - oy_), iy1 = std::min(ny_ - 1, cellOf(max_W.y()) - oy_);
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) f(GridIndex{ix, iy});
  }
}

template <typename F>
void GridMap::forEachOnLine(const Eigen::Vector2d& a_W, const Eigen::Vector2d& b_W, F&& f) const {
  if (!a_W.allFinite() || !b_W.allFinite()) return;
  // Coordinates in cells. The segment is first clipped (Liang & Barsky) to the map grown by two cells: no
  // cell outside the map is visited anyway, and a far end point (the fuzzer's 1e60 m) neither overflows the
  // int cells nor walks billions of cells. Inside the map the clipped segment crosses the same cells.
  // The clip runs in long double (x86-64: 64-bit mantissa, 15-bit exponent), in which neither the division
  // by the resolution nor the difference of two finite doubles overflows. A clipped end point lies exactly
  // on the box side that clipped it; its other coordinate is taken from the nearer end of the segment
  // (Liang & Barsky run from both ends), so that a far end point (1e60) does not cancel the near one away.
  double ax, ay, bx, by;
  {
    using LD = long double;
    const LD r = res_;
    const LD p0[2] = {a_W.x() / r, a_W.y() / r}, p1[2] = {b_W.x() / r, b_W.y() / r};
    const LD d[2] = {p1[0] - p0[0], p1[1] - p0[1]};
    const LD lo[2] = {ox_ - 2.0L, oy_ - 2.0L}, hi[2] = {static_cast<LD>(ox_) + nx_ + 2.0L, static_cast<LD>(oy_) + ny_ + 2.0L};
    struct Clip {
      LD t0 = 0.0L, t1 = 1.0L;    // parameters of the part inside the box
      int k0 = -1, k1 = -1;       // the coordinate whose side set t0 / t1 (-1: the segment's own end)
      LD side0 = 0.0L, side1 = 0.0L;
    };
    // Along o + t (sign d).
    const auto clip = [&](const LD* o, LD sign, Clip& c) {
      for (int k = 0; k < 2; ++k) {
        const LD e = sign * d[k];
        if (e == 0.0L) {
          if (o[k] < lo[k] || o[k] > hi[k]) return false;
          continue;
        }
        const LD t_lo = (lo[k] - o[k]) / e, t_hi = (hi[k] - o[k]) / e;
        const bool lo_first = e > 0.0L;  // not t_lo < t_hi: far away both round to the same parameter
        const LD ta = lo_first ? t_lo : t_hi, tb = lo_first ? t_hi : t_lo;
        if (ta > c.t0) {
          c.t0 = ta;
          c.k0 = k;
          c.side0 = lo_first ? lo[k] : hi[k];
        }
        if (tb < c.t1) {
          c.t1 = tb;
          c.k1 = k;
          c.side1 = lo_first ? hi[k] : lo[k];
        }
        if (c.t0 > c.t1) return false;
      }
      return true;
    };
    Clip f, g;  // from a forward, from b backward (g's parameters u = 1 - t)
    if (!clip(p0, 1.0L, f) || !clip(p1, -1.0L, g)) return;
    // Unclipped end points keep exactly the double quotient of the unclipped traversal. A clipped one is
    // computed from the clip run from its nearer end (which also decides the side it lies on).
    double out[2][2] = {{a_W.x() / res_, a_W.y() / res_}, {b_W.x() / res_, b_W.y() / res_}};
    const auto inside = [&](const LD* p) { return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1]; };
    const auto place = [&](double* q, LD t, int k_side, LD side, const LD* o, LD sign) {
      for (int k = 0; k < 2; ++k) q[k] = static_cast<double>(k == k_side ? side : o[k] + sign * t * d[k]);
    };
    if (!inside(p0)) {  // the entry point
      if (f.t0 <= 0.5L) {
        place(out[0], f.t0, f.k0, f.side0, p0, 1.0L);
      } else {
        place(out[0], g.t1, g.k1, g.side1, p1, -1.0L);
      }
    }
    if (!inside(p1)) {  // the exit point
      if (g.t0 <= 0.5L) {
        place(out[1], g.t0, g.k0, g.side0, p1, -1.0L);
      } else {
        place(out[1], f.t1, f.k1, f.side1, p0, 1.0L);
      }
    }
    ax = out[0][0];
    ay = out[0][1];
    bx = out[1][0];
    by = out[1][1];
  }
  int gx = static_cast<int>(std::floor(ax)), gy = static_cast<int>(std::floor(ay));
  const int gx_end = static_cast<int>(std::floor(bx)), gy_end = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const int sx = dx > 0.0 ? 1 : (dx < 0.0 ? -1 : 0), sy = dy > 0.0 ? 1 : (dy < 0.0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] at which the segment crosses the next vertical / horizontal lattice line.
  double t_max_x = sx > 0 ? (gx + 1 - ax) / dx : (sx < 0 ? (gx - ax) / dx : inf);
  double t_max_y = sy > 0 ? (gy + 1 - ay) / dy : (sy < 0 ? (gy - ay) / dy : inf);
  const double t_dx = sx != 0 ? 1.0 / std::abs(dx) : inf, t_dy = sy != 0 ? 1.0 / std::abs(dy) : inf;
  const auto visit = [&](int cx, int cy) {
    const GridIndex i{cx - ox_, cy - oy_};
    if (contains(i)) f(i);
  };
  // The walk takes exactly |gx_end - gx| steps in x and |gy_end - gy| in y, so it ends in the cell that
  // index() gives for b (the same floor), whatever the rounding of the accumulated crossing parameters.
  int steps_x = std::abs(gx_end - gx), steps_y = std::abs(gy_end - gy);
  visit(gx, gy);
  while (steps_x > 0 || steps_y > 0) {
    bool step_x = steps_y == 0, step_y = steps_x == 0;
    if (steps_x > 0 && steps_y > 0) {
      if (std::abs(t_max_x - t_max_y) <= 1e-12 * std::max(1.0, std::abs(t_max_x))) {
        // Through a lattice corner: the two side neighbours touch the segment at that point too.
        visit(gx + sx, gy);
        visit(gx, gy + sy);
        step_x = step_y = true;
      } else {
        step_x = t_max_x < t_max_y;
        step_y = !step_x;
      }
    }
    if (step_x) {
      gx += sx;
      t_max_x += t_dx;
      --steps_x;
    }
    if (step_y) {
      gy += sy;
      t_max_y += t_dy;
      --steps_y;
    }
    visit(gx, gy);
  }
}

}  // namespace perceptive
