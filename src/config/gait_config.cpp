#include "perceptive/config/gait_config.hpp"

#include "perceptive/common/errors.hpp"
#include "perceptive/config/yaml_reader.hpp"

namespace perceptive {

std::vector<GaitPattern> loadGaits(const std::string& path) {
  // Gait names are the top-level keys; YamlFile rejects a repeated key, so names are unique.
  const YamlFile file(path);
  const YamlSection root = file.root();
  const std::vector<std::string> names = root.keys();
  if (names.empty()) throw ConfigError(path + ": top level: expected at least one gait, got an empty map");
  const std::vector<std::string> leg_names(kLegNames.begin(), kLegNames.end());
  const ValueRange phase = ValueRange::halfOpen(0.0, 1.0);

  std::vector<GaitPattern> gaits;
  gaits.reserve(names.size());
  for (const std::string& name : names) {
    const YamlSection e = root.section(name);
    GaitPattern g;
    g.name = name;
    g.cycle_s = e.number("cycle_s", ValueRange::positive());
    const YamlSection legs = e.section("legs");
    legs.requireKeysAmong(leg_names);
    for (std::size_t leg = 0; leg < kNumLegs; ++leg) {
      const YamlSection l = legs.section(leg_names[leg]);
      g.liftoff_phase[leg] = l.number("liftoff_phase", phase);
      g.swing_fraction[leg] = l.number("swing_fraction", phase);
    }
    gaits.push_back(g);
  }
  file.checkNoUnknownKeys();
  return gaits;
}

}  // namespace perceptive
