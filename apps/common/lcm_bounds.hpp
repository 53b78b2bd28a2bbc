#pragma once
/// \file
/// Size checks on raw LCM buffers before anything is decoded from the network (issue #11). A subscriber
/// of a variable-length type subscribes with the raw-buffer handler, reads the array count at its fixed
/// wire offset (LCM encoding: the 8-byte type fingerprint, then the fields in declaration order,
/// big-endian, no padding) and drops a message whose count is over its bound, so a corrupt or hostile
/// count never reaches decode() (which would resize a std::vector to it). The offsets are those
/// documented in point_cloud_t.lcm and elevation_map_t.lcm; test/apps/lcm_bounds_test.cpp checks them
/// against encoded messages. Header-only, no allocation, never throws.
#include <cstddef>
#include <cstdint>

namespace perceptive::app {

/// Byte offset of point_cloud_t.num_values: fingerprint 8 + utime 8 + p_WS 3·8 + quat_WS 4·8.
inline constexpr std::size_t kPointCloudNumValuesOffset = 8 + 8 + 3 * 8 + 4 * 8;  // = 72
/// Byte offset of elevation_map_t.utime (after the fingerprint).
inline constexpr std::size_t kElevationMapUtimeOffset = 8;
/// Byte offsets of elevation_map_t.rows, .cols, .num_cells: fingerprint 8 + utime 8 + 3 doubles.
inline constexpr std::size_t kElevationMapRowsOffset = 8 + 8 + 3 * 8;  // = 40
inline constexpr std::size_t kElevationMapColsOffset = kElevationMapRowsOffset + 4;
inline constexpr std::size_t kElevationMapNumCellsOffset = kElevationMapRowsOffset + 8;  // = 48

/// Big-endian int32 at `offset` of `data` (size `size`); false if the buffer is too short.
inline bool peekInt32(const void* data, std::size_t size, std::size_t offset, std::int32_t& out) noexcept {
  if (data == nullptr || size < offset + 4) return false;
  const auto* b = static_cast<const std::uint8_t*>(data) + offset;
  out = static_cast<std::int32_t>((static_cast<std::uint32_t>(b[0]) << 24) | (static_cast<std::uint32_t>(b[1]) << 16) |
                                  (static_cast<std::uint32_t>(b[2]) << 8) | static_cast<std::uint32_t>(b[3]));
  return true;
}

/// Big-endian int64 at `offset`; false if the buffer is too short.
inline bool peekInt64(const void* data, std::size_t size, std::size_t offset, std::int64_t& out) noexcept {
  if (data == nullptr || size < offset + 8) return false;
  const auto* b = static_cast<const std::uint8_t*>(data) + offset;
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | b[i];
  out = static_cast<std::int64_t>(v);
  return true;
}

/// The LCM type fingerprint at the start of a buffer equals `hash` (Msg::getHash()).
inline bool fingerprintIs(const void* data, std::size_t size, std::int64_t hash) noexcept {
  std::int64_t h = 0;
  return peekInt64(data, size, 0, h) && h == hash;
}

/// Verdict of a bound check.
enum class BoundCheck {
  kOk,         ///< the count is within its bound: decode
  kTruncated,  ///< the buffer ends before the count
  kOverBound,  ///< the count is negative, over the bound or not of the required form: drop, count it
};

/// point_cloud_t: num_values must be >= 0, a multiple of 3 and at most 3 · max_points.
inline BoundCheck checkPointCloud(const void* data, std::size_t size, std::int64_t max_points) noexcept {
  std::int32_t n = 0;
  if (!peekInt32(data, size, kPointCloudNumValuesOffset, n)) return BoundCheck::kTruncated;
  if (n < 0 || n % 3 != 0 || static_cast<std::int64_t>(n) > 3 * max_points) return BoundCheck::kOverBound;
  return BoundCheck::kOk;
}

/// elevation_map_t: rows, cols and num_cells must be exactly the expected grid (rows · cols = num_cells).
inline BoundCheck checkElevationMap(const void* data, std::size_t size, std::int32_t rows,
                                    std::int32_t cols) noexcept {
  std::int32_t r = 0, c = 0, n = 0;
  if (!peekInt32(data, size, kElevationMapRowsOffset, r) || !peekInt32(data, size, kElevationMapColsOffset, c) ||
      !peekInt32(data, size, kElevationMapNumCellsOffset, n)) {
    return BoundCheck::kTruncated;
  }
  if (r != rows || c != cols || static_cast<std::int64_t>(n) != static_cast<std::int64_t>(rows) * cols) {
    return BoundCheck::kOverBound;
  }
  return BoundCheck::kOk;
}

}  // namespace perceptive::app
