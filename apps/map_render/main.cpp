// map_render: pictures of the elevation map built in-process from the simulator's camera (no LCM):
// loads a scenario's scene, puts the robot in its standing pose at --pose, captures --frames depth
// frames (6 Hz apart), integrates them with ElevationMapping, computes the TerrainLayers, and writes
// <out>_elevation.png, <out>_score.png and <out>_normal.png (render.hpp), optionally with footholds.
// It also prints how well the elevation reproduces the scene's true heights (sim_mapping.hpp).
// --save-map FILE writes the map (map_file.hpp); --map FILE renders a saved map instead of a scenario
// (the TerrainLayers are computed if the file has only an "elevation" layer).
//
//   map_render --scenario staircase --pose 0,0,0 --out docs/img/map_staircase
//   map_render --scenario step_up --footholds "1.2,0.1;1.2,-0.1" --out /tmp/step
//   map_render --scenario staircase --footholds-file footholds.txt --out /tmp/stairs
//   map_render --scenario staircase --save-map /tmp/stairs.json --out /tmp/stairs
//   map_render --map /tmp/stairs.json --out /tmp/again
// Foothold files: one foothold "x y" (or "x,y") in W [m] per line; '#' starts a comment.
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app_util.hpp"
#include "cli.hpp"
#include "map_file.hpp"
#include "perceptive/common/errors.hpp"
#include "render.hpp"
#include "sim_mapping.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::maptool;
namespace cli = perceptive::app::cli;

// "x,y;x,y;…" → points. \throws ConfigError naming the bad item.
std::vector<Eigen::Vector2d> parseFootholds(const std::string& text) {
  std::vector<Eigen::Vector2d> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    const auto v = cli::toNumberList(item, 2, 2);
    if (!v) throw ConfigError("--footholds: expected x,y;x,y;… (two numbers per foothold), got '" + item + "'");
    out.emplace_back((*v)[0], (*v)[1]);
  }
  return out;
}

std::vector<Eigen::Vector2d> readFootholdFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the foothold file");
  std::vector<Eigen::Vector2d> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    for (char& c : line) c = c == ',' ? ' ' : c;
    std::istringstream ls(line);
    double x, y;
    std::string rest;
    if (!(ls >> x)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
      throw ConfigError(path + ":" + std::to_string(n) + ": expected 'x y' (two numbers), got '" + line + "'");
    }
    if (!(ls >> y) || (ls >> rest) || !std::isfinite(x) || !std::isfinite(y)) {
      throw ConfigError(path + ":" + std::to_string(n) + ": expected 'x y' (two finite numbers), got '" + line + "'");
    }
    out.emplace_back(x, y);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("map_render: elevation / score / normal pictures of the map built from the simulated camera "
               "(in-process, no LCM)");
  std::string scenario, out_prefix, footholds_text, footholds_file, repo, map_in, map_out;
  std::vector<double> pose, range;
  int frames = 6, px = 8;
  double resolution = 0.0, ahead = 1.0;
  std::uint64_t seed = 1;
  auto* scenario_opt = app.add_option("--scenario", scenario, "scenario of config/scenarios.yaml (e.g. staircase)");
  auto* map_opt = app.add_option("--map", map_in, "render this map file (map_file.hpp) instead of a scenario");
  scenario_opt->excludes(map_opt);
  app.add_option("--save-map", map_out, "also write the map built from the scenario to this file")->excludes(map_opt);
  cli::addNumberList(app, "--pose", pose, 3, 3, "x,y,yaw", "base pose [m, m, rad]")->default_str("the scenario's start");
  app.add_option("--out", out_prefix, "output prefix: writes <out>_elevation.png, _score.png, _normal.png")->required();
  app.add_option("--frames", frames, "depth frames integrated (6 Hz apart)")->check(CLI::Range(1, 1000));
  app.add_option("--resolution", resolution, "cell size [m] (default: config/mapping.yaml)")->check(cli::positive());
  app.add_option("--ahead", ahead, "map centre in front of the base [m]");
  app.add_option("--px-per-cell", px, "pixels per cell side")->check(CLI::Range(1, 64));
  cli::addNumberList(app, "--range", range, 2, 2, "lo,hi", "elevation colour range [m]")->default_str("min,max");
  app.add_option("--footholds", footholds_text, "footholds to draw, x,y;x,y;… in W [m]");
  app.add_option("--footholds-file", footholds_file, "file of footholds, one 'x y' per line");
  app.add_option("--seed", seed, "camera noise seed");
  app.add_option("--repo", repo, "repository root")->default_str("found from the executable");
  if (const auto status = cli::parse(app, argc, argv, [&] {
        if (!range.empty() && !(range[1] > range[0])) throw CLI::ValidationError("--range", "expected lo < hi");
        if (scenario.empty() && map_in.empty()) throw CLI::RequiredError("--scenario or --map");
      })) {
    return *status;
  }
  if (repo.empty()) repo = perceptive::app::defaultRepoRoot();
  if (repo.empty()) {
    std::cerr << "map_render: cannot find the repository root; pass --repo DIR\n";
    return 3;
  }
  try {
    RenderOptions ro;
    ro.px_per_cell = px;
    if (!range.empty()) {
      ro.fixed_range = true;
      ro.range_lo = range[0];
      ro.range_hi = range[1];
    }
    if (!footholds_text.empty()) ro.footholds_W = parseFootholds(footholds_text);
    if (!footholds_file.empty()) {
      const std::vector<Eigen::Vector2d> f = readFootholdFile(footholds_file);
      ro.footholds_W.insert(ro.footholds_W.end(), f.begin(), f.end());
    }
    const auto writeAll = [&](const GridMap& map) {
      const std::pair<LayerKind, const char*> kinds[] = {
          {LayerKind::kElevation, "elevation"}, {LayerKind::kScore, "score"}, {LayerKind::kNormal, "normal"}};
      for (const auto& [kind, name] : kinds) {
        const std::string path = out_prefix + "_" + name + ".png";
        writePng(path, renderLayer(map, kind, ro));
        std::cout << "map_render: wrote " << path << "\n";
      }
    };
    if (!map_in.empty()) {
      GridMap map = readMapFile(map_in);
      if (map.layerIndex("score") < 0 || map.layerIndex("normal_z") < 0) {
        if (map.layerIndex("elevation") < 0) {
          throw ConfigError(map_in + ": key 'layers': expected an 'elevation' layer (or score and normals), got none");
        }
        const MappingConfig mapping = loadMappingConfig(repo + "/config/mapping.yaml");
        TerrainLayers(map, loadFootholdConfig(repo + "/config/foothold.yaml"), mapping.edge_sharpening,
                      mapping.normals)
            .compute(map);
      }
      std::cout << "map_render: " << map_in << ", " << map.sizeX() << " x " << map.sizeY() << " cells of "
                << map.resolution() << " m\n";
      writeAll(map);
      return 0;
    }
    ScenarioConfig chosen;
    bool found = false;
    for (const ScenarioConfig& s : loadScenarios(repo + "/config/scenarios.yaml")) {
      if (s.name == scenario) {
        chosen = drawScenario(s, seed);  // a random family: the terrain of --seed
        found = true;
      }
    }
    if (!found) throw ConfigError(repo + "/config/scenarios.yaml: no scenario '" + scenario + "'");
    const sim::SimScene scene = sim::loadScene(chosen.scene, repo);  // ConfigError names file and key
    SimMappingOptions options = loadSimMappingOptions(repo);
    if (resolution > 0.0) options.mapping.grid.resolution_m = resolution;
    options.ahead_m = ahead;
    options.camera.seed = seed;

    // The robot in its standing pose (keyframe "standing") at the requested base pose.
    sim::MjDataPtr d(mj_makeData(scene.model.get()));
    sim::StartPose start;
    const int key = mj_name2id(scene.model.get(), mjOBJ_KEY, "standing");
    const double z_stand = scene.model->key_qpos[key * scene.model->nq + 2];
    start.p_WB = pose.empty() ? Eigen::Vector3d(chosen.p_W_start.x(), chosen.p_W_start.y(), z_stand)
                              : Eigen::Vector3d(pose[0], pose[1], z_stand);
    start.yaw = pose.empty() ? chosen.yaw_start : pose[2];
    // Stand on whatever is below the base (e.g. a down flight's top floor).
    const TerrainTruth truth(*scene.model, scene.index);
    const double ground = truth.height(start.p_WB.x(), start.p_WB.y());
    if (std::isfinite(ground)) start.p_WB.z() += ground;
    sim::setStartPose(*scene.model, scene.index, start, *d);

    SimMapping mapping(*scene.model, scene.index, options);
    std::size_t points = 0;
    for (int k = 0; k < frames; ++k) points += mapping.captureAndIntegrate(*d, k / 6.0).used;
    mapping.computeLayers();
    const GridMap& map = mapping.map();
    const MapAccuracy acc = compareWithTruth(map, map.layerIndex("elevation"), truth);
    std::cout << "map_render: " << scenario << ", base (" << start.p_WB.x() << ", " << start.p_WB.y() << ", yaw "
              << start.yaw << "), " << frames << " frames, " << points / static_cast<std::size_t>(frames)
              << " points per frame, " << map.sizeX() << " x " << map.sizeY() << " cells of " << map.resolution()
              << " m\nmap_render: elevation vs true heights: " << acc.summary() << "\n";

    if (!map_out.empty()) {
      writeMapFile(map_out, map);
      std::cout << "map_render: wrote " << map_out << "\n";
    }
    writeAll(map);
  } catch (const std::exception& e) {
    std::cerr << "map_render: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
