#pragma once
/// \file
/// The terrain seam between the app and the 400 Hz loop. The controller asks its TerrainSource for the
/// terrain at the start of every tick and uses that snapshot for the whole tick (foothold heights and
/// search, swing-over heights of eq. (13), eq. (14) adaptation, friction-cone normals). The app replaces
/// the terrain (e.g. the elevation map at 6 Hz, from its mapping thread) without locks or allocation:
/// LatestTerrain<T> is a triple buffer of T (common/latest_value.hpp) whose slots the producer fills in
/// place; the snapshot the tick holds is never written while the tick uses it.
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
};

/// A TerrainSource over a lock-free latest-value buffer of a concrete terrain type T (a Terrain).
/// Producer (one thread): fill writeSlot() completely, then publish(). Consumer: the tick's acquire().
template <typename T>
class LatestTerrain final : public TerrainSource {
 public:
  LatestTerrain() = default;
  /// Every slot starts as a copy of `prototype` (preallocate a grid map once here).
  explicit LatestTerrain(const T& prototype) : buffer_(prototype) {}

  T& writeSlot() noexcept { return buffer_.writeSlot(); }
  void publish() noexcept { buffer_.publish(); }
  void publish(const T& terrain) noexcept { buffer_.publish(terrain); }

  const Terrain* acquire() noexcept override {
    buffer_.fetch();
    return buffer_.hasValue() ? &buffer_.read() : nullptr;
  }

 private:
  LatestValue<T> buffer_;
};

}  // namespace perceptive
