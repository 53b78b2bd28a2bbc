// libFuzzer target (issue #15): every YAML configuration loader on arbitrary text (seeded with the
// shipped config/ files). The first byte selects the loader, the rest is the file. A loader must return a
// config or throw ConfigError whose message starts with the file's path; any other exception (a yaml-cpp
// exception leaking through, std::bad_alloc from a count read from the file, ...), a crash or a hang is a
// bug. The loaders read paths, so the text goes through one temporary file per fuzzing process.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "app_config.hpp"
#include "campaign.hpp"
#include "fuzz_check.hpp"
#include "perceptive/common/errors.hpp"
#include "perceptive/config/controller_config.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/gait_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/config/robot_config.hpp"
#include "perceptive/config/scenario_config.hpp"

namespace {

const std::string& tempPath() {
  static const std::string path = "/tmp/perceptive_fuzz_yaml_" + std::to_string(::getpid()) + ".yaml";
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string& path = tempPath();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  FUZZ_CHECK(f != nullptr);
  FUZZ_CHECK(std::fwrite(data + 1, 1, size - 1, f) == size - 1);
  std::fclose(f);
  try {
    switch (data[0] % 8) {
      case 0: (void)perceptive::loadControllerConfig(path); break;
      case 1: (void)perceptive::loadFootholdConfig(path); break;
      case 2: (void)perceptive::loadGaits(path); break;
      case 3: (void)perceptive::loadMappingConfig(path); break;
      case 4: (void)perceptive::loadRobotConfig(path); break;
      case 5: (void)perceptive::loadScenarios(path); break;
      case 6: (void)perceptive::app::loadAppConfig(path); break;
      default: (void)perceptive::app::loadCampaign(path); break;
    }
  } catch (const perceptive::ConfigError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind(path, 0) == 0);  // the message names the file first
  }
  return 0;
}
