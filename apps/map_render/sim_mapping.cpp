#include "sim_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "perceptive/common/errors.hpp"

namespace perceptive::maptool {

namespace {

constexpr double kRayTop_m = 10.0;  // vertical truth rays start this high (above any generated terrain)

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  // Nearest rank: the smallest value with at least q · n values at or below it.
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  const std::size_t i = std::min(v.size() - 1, k == 0 ? 0 : k - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

}  // namespace

TerrainTruth::TerrainTruth(const mjModel& m, const sim::SceneIndex& index)
    : m_(m), index_(index), d_(mj_makeData(&m)) {
  mj_forward(&m_, d_.get());
}

double TerrainTruth::height(double x, double y) const {
  const double p[3] = {x, y, kRayTop_m};
  const double down[3] = {0.0, 0.0, -1.0};
  const double t = sim::castRay(m_, *d_, index_.terrain_collision_geoms, p, down);
  return t < 0.0 ? std::numeric_limits<double>::quiet_NaN() : kRayTop_m - t;
}

void TerrainTruth::footprintRange(const Eigen::Vector2d& corner_W, double r, int samples, double& lo,
                                  double& hi) const {
  lo = std::numeric_limits<double>::infinity();
  hi = -std::numeric_limits<double>::infinity();
  const int k = std::max(2, samples);
  const double span = r - 1e-6;  // half-open cell: stop 1 µm short of the upper boundary
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) {
      const double h = height(corner_W.x() + span * i / (k - 1), corner_W.y() + span * j / (k - 1));
      if (std::isnan(h)) continue;
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
  }
  if (!(hi >= lo)) lo = hi = std::numeric_limits<double>::quiet_NaN();
}

std::string MapAccuracy::summary() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "valid %zu/%zu cells (%.1f %%), error p50 %.4f p95 %.4f max %.4f m (%.1f %% within 2 cm), "
                "strict p95 %.4f max %.4f m, bias %+.4f m; edge cells %zu (p95 %.4f m), others p95 %.4f m",
                valid, cells, 100.0 * coverage, p50_m, p95_m, max_m, 100.0 * within_2cm, strict_p95_m,
                strict_max_m, mean_signed_m, edge_cells, edge_p95_m, flat_p95_m);
  return buf;
}

MapAccuracy compareWithTruth(const GridMap& map, int layer, const TerrainTruth& truth, int samples,
                             double edge_threshold_m, double margin_m) {
  MapAccuracy a;
  a.cells = static_cast<std::size_t>(map.sizeX()) * static_cast<std::size_t>(map.sizeY());
  std::vector<double> all, strict, flat, edge;
  double sum_signed = 0.0;
  std::size_t within = 0;
  const double r = map.resolution();
  for (int iy = 0; iy < map.sizeY(); ++iy) {
    for (int ix = 0; ix < map.sizeX(); ++ix) {
      const GridIndex i{ix, iy};
      const float hf = map.at(layer, i);
      if (!std::isfinite(hf)) continue;
      const double h = hf;
      const Eigen::Vector2d corner = map.position(i) - Eigen::Vector2d::Constant(0.5 * r);
      double lo0, hi0, lo, hi;
      truth.footprintRange(corner, r, samples, lo0, hi0);
      truth.footprintRange(corner - Eigen::Vector2d::Constant(margin_m), r + 2.0 * margin_m, samples, lo, hi);
      if (std::isnan(hi0) || std::isnan(hi)) continue;  // no terrain below (not above a floor plane)
      ++a.valid;
      const double e = h < lo ? lo - h : (h > hi ? h - hi : 0.0);
      all.push_back(e);
      strict.push_back(std::abs(h - hi0));
      within += e <= 0.02 ? 1 : 0;
      if (hi - lo > edge_threshold_m) {
        edge.push_back(e);
      } else {
        flat.push_back(e);
        sum_signed += h - hi0;
      }
    }
  }
  a.edge_cells = edge.size();
  a.coverage = a.cells > 0 ? static_cast<double>(a.valid) / static_cast<double>(a.cells) : 0.0;
  if (a.valid > 0) {
    a.within_2cm = static_cast<double>(within) / static_cast<double>(a.valid);
    a.max_m = *std::max_element(all.begin(), all.end());
    a.strict_max_m = *std::max_element(strict.begin(), strict.end());
  }
  if (!flat.empty()) a.mean_signed_m = sum_signed / static_cast<double>(flat.size());
  a.p50_m = percentile(all, 0.5);
  a.p95_m = percentile(all, 0.95);
  a.strict_p95_m = percentile(strict, 0.95);
  a.flat_p95_m = percentile(flat, 0.95);
  a.edge_p95_m = percentile(edge, 0.95);
  return a;
}

SimMappingOptions loadSimMappingOptions(const std::string& repo_dir) {
  SimMappingOptions o;
  o.mapping = loadMappingConfig(repo_dir + "/config/mapping.yaml");
  o.foothold = loadFootholdConfig(repo_dir + "/config/foothold.yaml");
  return o;
}

sim::SimScene loadScenarioScene(const std::string& repo_dir, const std::string& name) {
  const std::string path = repo_dir + "/config/scenarios.yaml";
  std::string names;
  for (const ScenarioConfig& s : loadScenarios(path)) {
    if (s.name == name) return sim::loadScene(s.scene, repo_dir);
    names += (names.empty() ? "" : ", ") + s.name;
  }
  throw ConfigError(path + ": no scenario '" + name + "' (expected one of " + names + ")");
}

SimMapping::SimMapping(const mjModel& m, const sim::SceneIndex& index, const SimMappingOptions& options)
    : index_(index),
      options_(options),
      camera_(m, index, options.camera),
      mapping_(options.mapping, Eigen::Vector2d(options.ahead_m, 0.0)),
      layers_(mapping_.map(), options.foothold, options.mapping.edge_sharpening, options.mapping.normals) {}

Eigen::Vector2d SimMapping::mapCentre(const Eigen::Vector3d& p_WB, double yaw) const {
  return p_WB.head<2>() + options_.ahead_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
}

ElevationUpdateStats SimMapping::captureAndIntegrate(const mjData& d, double t_s) {
  camera_.capture(d, frame_);
  // Base pose from the robot's free joint (qpos base_qpos + 0..6: position, quaternion w x y z).
  const double* q = d.qpos + index_.base_qpos;
  const Eigen::Vector3d p_WB(q[0], q[1], q[2]);
  const Eigen::Quaterniond q_WB(q[3], q[4], q[5], q[6]);
  const Eigen::Vector3d x_B = q_WB.normalized() * Eigen::Vector3d::UnitX();
  mapping_.recenter(mapCentre(p_WB, std::atan2(x_B.y(), x_B.x())));
  for (int leg = 0; leg < 4; ++leg) {
    const double* g = d.geom_xpos + 3 * index_.foot_geom[static_cast<std::size_t>(leg)];
    feet_W_[static_cast<std::size_t>(leg)] = Eigen::Vector3d(g[0], g[1], g[2]);
  }
  return mapping_.update(cloudOf(frame_, t_s, feet_W_.data(), feet_W_.size()));
}

PointCloudInput cloudOf(const sim::DepthFrame& frame, double t_s, const Eigen::Vector3d* p_W_body,
                        std::size_t num_body) {
  PointCloudInput in;
  in.t_s = t_s;
  in.p_WS = frame.p_WS;
  in.q_WS = frame.q_WS;
  // Eigen::Vector3f is three contiguous floats (no padding), so the frame's storage is the triples.
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be three packed floats");
  in.points_S = frame.points.empty() ? nullptr : frame.points.front().data();
  in.num_points = frame.points.size();
  in.p_W_body = p_W_body;
  in.num_body = num_body;
  return in;
}

std::vector<float> subsamplePoints(const sim::DepthFrame& frame, std::size_t count) {
  const std::size_t n = frame.points.size();
  const std::size_t k = std::min(count, n);
  std::vector<float> out;
  out.reserve(3 * k);
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector3f& p = frame.points[(i * n) / k];
    out.insert(out.end(), {p.x(), p.y(), p.z()});
  }
  return out;
}

}  // namespace perceptive::maptool
