#pragma once
/// \file
/// The elevation map between the LCM wire (elevation_map_t) and the controller's 400 Hz loop (issue #11).
///
///  * gridMapToMessage (mapper side): GridMap → elevation_map_t, unwrapped from the circular buffer into
///    the row-major layout of elevation_map_t.lcm (row r along +x_W = map index ix, column c along +y_W =
///    iy, element r · cols + c).
///  * messageToGridMap (controller side): the inverse, into a preallocated GridMap of the same grid
///    (moveTo the message's centre, then every cell written; no allocation).
///  * MapHandoff (controller side): a TerrainSource. The LCM thread checks a raw ELEVATION_MAP buffer
///    (fingerprint; rows, cols, num_cells exactly the grid of config/mapping.yaml, before decoding),
///    decodes it into a staging message sized at construction, and hands it over on request: convert into
///    the write slot of a triple buffer (common/latest_value.hpp) of {GridMap, utime} and publish. The
///    tick's acquire() takes the latest slot. No locks, no allocation after construction. The slot carries
///    the map's utime with it, so the tick knows how old the map it uses is (staleness).
#include <perceptive_lcm/elevation_map_t.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "perceptive/common/latest_value.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/grid_map.hpp"
#include "perceptive/map/terrain_source.hpp"

namespace perceptive::app {

/// Layers of a map received from elevation_map_t, in message order.
inline const std::vector<std::string>& messageMapLayers() {
  static const std::vector<std::string> layers = {"elevation", "variance", "score",
                                                  "normal_x",  "normal_y", "normal_z"};
  return layers;
}

/// The source layers of gridMapToMessage (indices into the mapper's GridMap).
struct MapMessageSource {
  int elevation = -1;  ///< height sent as elevation (the mapper sends its in-painted layer)
  int measured = -1;   ///< measured height: where it is NaN the cell was in-painted
  int variance = -1;   ///< variance of measured cells
  int score = -1, normal_x = -1, normal_y = -1, normal_z = -1;
  /// Variance sent for in-painted cells (never measured) [m²]: mapping.yaml variance.max_m2.
  float inpainted_variance_m2 = 0.01f;

  /// The layers of a map that has messageMapLayers() (a map built to be sent as it is: its elevation is
  /// also its measured height), resolved by name as MessageMapLayers::resolve does.
  static MapMessageSource ofMessageLayers(const GridMap& map);
};

/// Writes `map` into `msg` (utime, centre, resolution, rows = sizeX, cols = sizeY, six layers). A cell
/// whose `elevation` is NaN has every layer NaN (the NaN convention of elevation_map_t.lcm). Resizes the
/// message's vectors (allocates only when the size changes). Precondition: valid layer indices.
void gridMapToMessage(const GridMap& map, const MapMessageSource& source, std::int64_t utime,
                      perceptive_lcm::elevation_map_t& msg);

/// Why a message did not fit a map.
enum class MapFit { kOk, kWrongSize, kWrongResolution, kOffLattice };

/// Indices of messageMapLayers() in a GridMap (resolved once).
struct MessageMapLayers {
  int elevation = -1, variance = -1, score = -1, normal_x = -1, normal_y = -1, normal_z = -1;
  /// Resolves them in `map`; false if one is missing.
  bool resolve(const GridMap& map) noexcept;
};

/// A received height beyond this magnitude is corrupt [m] (the cell is made unknown).
inline constexpr float kMaxAbsMapHeight_m = 1e4f;

/// Writes `msg` into `map` (which has the messageMapLayers()): checks rows == sizeX, cols == sizeY,
/// num_cells and the layer sizes, the resolution (relative 1e-9) and that the centre lies on the map's
/// lattice (within 1e-6 m), moves the map to it and writes every cell. On a mismatch nothing is written.
/// Cells are not trusted (issue #15; the fuzzer found downward normals reaching the friction cones):
///  * a height that is not finite or beyond kMaxAbsMapHeight_m, or a variance that is not finite and
///    positive, makes the whole cell unknown (every layer NaN);
///  * a score that is not finite becomes 1 (the worst), one outside [0, 1] is clamped;
///  * a normal that is not finite, not of norm in [0.5, 2] or not upward (n_z > 0) becomes NaN (the map
///    then takes the normal from its heights, GridMap::normal).
/// Each cell changed so counts once in `*sanitized_cells` (if given). Never allocates or throws.
MapFit messageToGridMap(const perceptive_lcm::elevation_map_t& msg, const MessageMapLayers& layers,
                        GridMap& map, std::uint64_t* sanitized_cells = nullptr) noexcept;

/// Counters of a MapHandoff (LCM thread).
struct MapHandoffCounters {
  std::uint64_t received = 0;          ///< ELEVATION_MAP messages seen
  std::uint64_t rejected_size = 0;     ///< rows/cols/num_cells not the configured grid: dropped before decode
  std::uint64_t decode_errors = 0;     ///< wrong type or truncated
  std::uint64_t rejected_geometry = 0; ///< resolution or centre did not fit the map (not handed over)
  std::uint64_t staged = 0;            ///< decoded into the staging message
  std::uint64_t handed_over = 0;       ///< published to the tick
  std::uint64_t cells_sanitized = 0;   ///< cells of handed-over maps made unknown or repaired (messageToGridMap)
};

class MapHandoff final : public TerrainSource {
 public:
  /// Preallocates the three slots and the staging message for the grid of config/mapping.yaml.
  /// \throws std::invalid_argument from GridMap on a bad grid (start-up only).
  explicit MapHandoff(const GridConfig& grid);

  // ---- LCM thread (the producer) ----
  /// Checks and decodes one raw ELEVATION_MAP buffer into the staging message (replacing a staged one
  /// not yet handed over). Returns true if it was staged. Never allocates or throws.
  bool receive(const void* data, std::size_t size) noexcept;
  /// Converts the staged message into the write slot and publishes it. Returns false (nothing handed
  /// over; counted in rejected_geometry) if its geometry does not fit, or if nothing is staged.
  bool handOver() noexcept;
  bool hasStaged() const noexcept { return staged_; }
  /// utime of the staged message, -1 if none.
  std::int64_t stagedUtime() const noexcept { return staged_ ? staging_.utime : -1; }
  /// utime of the last map handed over, -1 if none.
  std::int64_t handedUtime() const noexcept { return handed_utime_; }
  const MapHandoffCounters& counters() const noexcept { return counters_; }
  int rows() const noexcept { return rows_; }
  int cols() const noexcept { return cols_; }

  // ---- the tick's thread (the consumer) ----
  /// The latest handed-over map, nullptr before the first. TerrainSource contract: no allocation, no
  /// block, no throw.
  const Terrain* acquire() noexcept override;
  /// utime of the map returned by the last acquire(), -1 if it returned none.
  std::int64_t acquiredUtime() const noexcept { return acquired_utime_; }
  /// The same in seconds (RobotState::t_s = utime · 1e-6), NaN if none: the controller's map age.
  double acquiredStampS() const noexcept override {
    return acquired_utime_ >= 0 ? 1e-6 * static_cast<double>(acquired_utime_) : std::numeric_limits<double>::quiet_NaN();
  }
  /// Number of acquire() calls (lets the caller tell whether a tick acquired).
  std::uint64_t acquires() const noexcept { return acquires_; }

 private:
  struct Slot {
    GridMap map;
    std::int64_t utime = -1;
  };
  int rows_, cols_;
  MessageMapLayers layers_;
  LatestValue<Slot> buffer_;
  perceptive_lcm::elevation_map_t staging_{};
  bool staged_ = false;
  std::int64_t handed_utime_ = -1;
  MapHandoffCounters counters_;
  std::int64_t acquired_utime_ = -1;
  std::uint64_t acquires_ = 0;
};

}  // namespace perceptive::app
