#pragma once
/// \file
/// JSON of the apps (statistics, simulator summary, trial report) on nlohmann-json: `Json` keeps object
/// members in insertion order so reports read in a fixed layout; non-finite numbers are written as null
/// (nlohmann's dump does so). Not for real-time code: every operation may allocate.
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace perceptive::app {

using Json = nlohmann::ordered_json;

/// Reads and parses the whole file at `path`. \throws std::runtime_error naming the file.
inline Json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return Json::parse(text.str());
  } catch (const Json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

/// Writes `value.dump(2)` plus a newline to `path`. \throws std::runtime_error naming the file.
inline void writeJsonFile(const std::string& path, const Json& value) {
  std::ofstream out(path);
  out << value.dump(2) << '\n';
  out.flush();
  if (!out) throw std::runtime_error(path + ": cannot write the file");
}

}  // namespace perceptive::app
