#include "map_file.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <vector>

#include "json_file.hpp"
#include "perceptive/common/errors.hpp"

namespace perceptive::maptool {

namespace {

using app::Json;

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& expected,
                       const std::string& got) {
  throw ConfigError(path + ": key '" + key + "': expected " + expected + ", got " + got);
}

std::string typeOf(const Json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "the number " + j.dump();
  if (j.is_string()) return "the string " + j.dump();
  if (j.is_array()) return "an array of " + std::to_string(j.size());
  return "an object";
}

const Json& member(const std::string& path, const Json& obj, const std::string& key) {
  if (!obj.contains(key)) fail(path, key, "a value", "none (missing)");
  return obj.at(key);
}

std::array<int, 2> intPair(const std::string& path, const Json& root, const std::string& key, int min) {
  const Json& j = member(path, root, key);
  const std::string what = min > std::numeric_limits<int>::min() ? "two integers >= " + std::to_string(min)
                                                                  : "two integers";
  if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer()) {
    fail(path, key, what, typeOf(j));
  }
  const long long a = j[0].get<long long>(), b = j[1].get<long long>();
  const long long lim = 1LL << 24;  // keeps cells * resolution well inside double and int
  if (a < min || b < min || std::llabs(a) > lim || std::llabs(b) > lim) fail(path, key, what, j.dump());
  return {static_cast<int>(a), static_cast<int>(b)};
}

}  // namespace

void writeMapFile(const std::string& path, const GridMap& map) {
  Json j = Json::object();
  j["format"] = "perceptive_grid_map";
  j["version"] = 1;
  j["resolution_m"] = map.resolution();
  j["size"] = Json::array({map.sizeX(), map.sizeY()});
  j["corner_cell"] = Json::array({map.cornerCellX(), map.cornerCellY()});
  Json layers = Json::object();
  for (const std::string& name : map.layerNames()) {
    const int l = map.layerIndex(name);
    Json values = Json::array();
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      for (int ix = 0; ix < map.sizeX(); ++ix) {
        const float v = map.at(l, {ix, iy});
        if (std::isfinite(v)) {
          values.push_back(static_cast<double>(v));
        } else {
          values.push_back(nullptr);
        }
      }
    }
    layers[name] = std::move(values);
  }
  j["layers"] = std::move(layers);
  std::ofstream out(path);
  out << j.dump() << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write the map file");
}

GridMap readMapFile(const std::string& path) {
  const Json root = app::readJsonFile(path);
  if (!root.is_object()) fail(path, "", "an object", typeOf(root));
  for (const auto& [key, value] : root.items()) {
    (void)value;
    if (key != "format" && key != "version" && key != "resolution_m" && key != "size" && key != "corner_cell" &&
        key != "layers") {
      fail(path, key, "no such key (allowed: format, version, resolution_m, size, corner_cell, layers)", "it");
    }
  }
  const Json& format = member(path, root, "format");
  if (format != "perceptive_grid_map") fail(path, "format", "\"perceptive_grid_map\"", typeOf(format));
  const Json& version = member(path, root, "version");
  if (version != 1) fail(path, "version", "1", typeOf(version));
  const Json& res = member(path, root, "resolution_m");
  if (!res.is_number() || !(res.get<double>() > 0.0) || !std::isfinite(res.get<double>())) {
    fail(path, "resolution_m", "a number > 0", typeOf(res));
  }
  const double r = res.get<double>();
  const std::array<int, 2> size = intPair(path, root, "size", 1);
  const std::array<int, 2> corner = intPair(path, root, "corner_cell", std::numeric_limits<int>::min());
  const Json& layers = member(path, root, "layers");
  if (!layers.is_object() || layers.empty()) fail(path, "layers", "an object of at least one layer", typeOf(layers));

  std::vector<std::string> names;
  for (const auto& [name, values] : layers.items()) {
    (void)values;
    names.push_back(name);
  }
  const Eigen::Vector2d centre((corner[0] + 0.5 * size[0]) * r, (corner[1] + 0.5 * size[1]) * r);
  GridMap map(size[0] * r, size[1] * r, r, names, centre);
  const std::size_t n = static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]);
  for (const std::string& name : names) {
    const Json& values = layers.at(name);
    const std::string key = "layers." + name;
    if (!values.is_array() || values.size() != n) {
      fail(path, key, std::to_string(n) + " values (" + std::to_string(size[0]) + " x " + std::to_string(size[1]) + ")",
           typeOf(values));
    }
    const int l = map.layerIndex(name);
    for (std::size_t k = 0; k < n; ++k) {
      const Json& v = values[k];
      if (!v.is_null() && !v.is_number()) {
        fail(path, key + "[" + std::to_string(k) + "]", "a number or null", typeOf(v));
      }
      const GridIndex i{static_cast<int>(k % static_cast<std::size_t>(size[0])),
                        static_cast<int>(k / static_cast<std::size_t>(size[0]))};
      map.at(l, i) = v.is_null() ? std::numeric_limits<float>::quiet_NaN() : v.get<float>();
    }
  }
  return map;
}

}  // namespace perceptive::maptool
