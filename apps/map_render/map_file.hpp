#pragma once
/// \file
/// A small file format for a GridMap, so that a map made elsewhere (a test, the mapper app, a log) can be
/// rendered by map_render: one JSON object (nlohmann-json, apps/common/json_file.hpp)
/// ```
/// { "format": "perceptive_grid_map", "version": 1,
///   "resolution_m": 0.035,            // cell side [m], > 0
///   "size": [46, 46],                 // cells in x and y, >= 1 each
///   "corner_cell": [-5, -23],         // global lattice cell (gx, gy) of the corner (grid_map.hpp)
///   "layers": { "elevation": [ ... ], "score": [ ... ] } }   // any layers, at least one
/// ```
/// Each layer holds size[0] · size[1] values in map order — index ix + size[0] · iy, x fastest, from the
/// corner (minimum x and y) — as numbers [SI units], null for unknown (NaN). The corner of the map in W is
/// corner_cell · resolution_m. No other key is allowed.
#include <string>

#include "perceptive/map/grid_map.hpp"

namespace perceptive::maptool {

/// Writes every layer of `map`. \throws std::runtime_error naming the file if it cannot be written.
void writeMapFile(const std::string& path, const GridMap& map);

/// Reads a map file. \throws ConfigError "<file>: key '<key>': expected …, got …" for a missing,
///   mistyped, out-of-range or unknown key, or a layer of the wrong length; the JSON parser's message
///   (with the file name) for malformed JSON.
GridMap readMapFile(const std::string& path);

}  // namespace perceptive::maptool
