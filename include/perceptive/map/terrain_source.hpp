#pragma once
/// \file
/// The terrain seam between the app and the 400 Hz loop. The controller asks its TerrainSource for the
/// terrain at the start of every tick and uses that snapshot for the whole tick (foothold heights and
/// search, swing-over heights of eq. (13), eq. (14) adaptation, friction-cone normals). The app replaces
/// the terrain (e.g. the elevation map at 6 Hz, from its mapping thread) without locks or allocation:
/// LatestTerrain<T> is a triple buffer of T (common/latest_value.hpp) whose slots the producer fills in
/// place; the snapshot the tick holds is never written while the tick uses it.
#include <limits>

#include "perceptive/common/latest_value.hpp"
#include "perceptive/map/terrain.hpp"

namespace perceptive {

/// Where a controller gets the terrain of a tick.
class TerrainSource {
 public:
  virtual ~TerrainSource() = default;
  /// Called once at the start of a tick, on the tick's thread. Returns the terrain to use for this tick
  /// (nullptr: none, e.g. no map yet), valid until the next call. Must not allocate, block or throw.
  virtual const Terrain* acquire() noexcept = 0;
  /// Capture time [s] of the terrain the last acquire() returned, on the clock of RobotState::t_s (the
  /// controller compares it with max_map_age_s, issue #15); NaN if unknown or none (never stale).
  virtual double acquiredStampS() const noexcept { return std::numeric_limits<double>::quiet_NaN(); }
};

/// A TerrainSource over a lock-free latest-value buffer of a concrete terrain type T (a Terrain).
/// Producer (one thread): fill writeSlot() completely, then publish(stamp). Consumer: the tick's acquire().
/// The stamp (capture time [s], the clock of RobotState::t_s) travels with the terrain; NaN: never stale.
template <typename T>
class LatestTerrain final : public TerrainSource {
 public:
  LatestTerrain() = default;
  /// Every slot starts as a copy of `prototype` (preallocate a grid map once here).
  explicit LatestTerrain(const T& prototype) : buffer_(Stamped{prototype, kNoStamp}) {}

  T& writeSlot() noexcept { return buffer_.writeSlot().terrain; }
  void publish(double stamp_s = kNoStamp) noexcept {
    buffer_.writeSlot().stamp_s = stamp_s;
    buffer_.publish();
  }
  void publish(const T& terrain, double stamp_s = kNoStamp) noexcept {
    Stamped& slot = buffer_.writeSlot();
    slot.terrain = terrain;
    slot.stamp_s = stamp_s;
    buffer_.publish();
  }

  const Terrain* acquire() noexcept override {
    buffer_.fetch();
    stamp_s_ = buffer_.hasValue() ? buffer_.read().stamp_s : kNoStamp;
    return buffer_.hasValue() ? &buffer_.read().terrain : nullptr;
  }
  double acquiredStampS() const noexcept override { return stamp_s_; }

 private:
  static constexpr double kNoStamp = std::numeric_limits<double>::quiet_NaN();
  struct Stamped {
    T terrain;
    double stamp_s = kNoStamp;
  };
  LatestValue<Stamped> buffer_;
  double stamp_s_ = kNoStamp;
};

}  // namespace perceptive
