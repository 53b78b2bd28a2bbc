#pragma once
// Helpers of the config tests: fixture files written to a per-test temporary directory, copies of the
// shipped config files with one textual change, and the what() text of a ConfigError.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "perceptive/common/errors.hpp"

namespace perceptive::test {

/// Absolute path of a file in the repository, e.g. repoPath("config/robot.yaml").
inline std::string repoPath(const std::string& relative) {
  return std::string(PERCEPTIVE_SOURCE_DIR) + "/" + relative;
}

/// A scratch directory under the build tree, unique to the running test (and process), created on first use.
inline std::filesystem::path testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name =
      std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid());
  const std::filesystem::path dir = std::filesystem::path(PERCEPTIVE_BINARY_DIR) / "config_test_tmp" / name;
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes `content` to `<testDir()>/<file_name>` and returns the path.
inline std::string writeFixture(const std::string& file_name, const std::string& content) {
  const std::filesystem::path p = testDir() / file_name;
  std::ofstream(p) << content;
  return p.string();
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Copy of the shipped `config/<name>` with the single occurrence of `from` replaced by `to`, written to
/// the test directory under the same name. Fails the test if `from` does not occur exactly once.
inline std::string mutatedConfig(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = readText(repoPath("config/" + name));
  const std::size_t pos = text.find(from);
  const bool once = pos != std::string::npos && text.find(from, pos + 1) == std::string::npos;
  EXPECT_TRUE(once) << "'" << from << "' must occur exactly once in config/" << name;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return writeFixture(name, text);
}

/// Runs `f` and returns the what() of the ConfigError it throws, or a marker string if it throws none.
template <class F>
std::string configError(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no ConfigError thrown>";
}

}  // namespace perceptive::test
