// libFuzzer target (issue #15): the mapper's point-cloud integration, ElevationMapping::update (paper
// Sec. III: Kalman fusion, body-point rejection, drift compensation, visibility cleanup) followed by
// TerrainLayers::compute (in-painting, normals, eq. (5) score), on the shipped config/mapping.yaml and
// config/foothold.yaml. The input is up to four clouds, each a raw sensor pose (any doubles: NaN, 1e30,
// a zero quaternion), body points and capsules, a map recentre and raw float points. Invariants after every
// cloud: each cell is unknown (NaN) or finite with a positive finite variance; the score layer is NaN or in
// [0, 1]; normals are NaN or unit with n_z >= 0; the update's counts add up.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_check.hpp"
#include "perceptive/config/foothold_config.hpp"
#include "perceptive/config/mapping_config.hpp"
#include "perceptive/map/elevation_mapping.hpp"
#include "perceptive/map/terrain_layers.hpp"

namespace {

using perceptive::BodyCapsule;
using perceptive::ElevationMapping;
using perceptive::GridIndex;
using perceptive::GridMap;

struct Setup {
  perceptive::MappingConfig mapping = perceptive::loadMappingConfig(perceptive::fuzz::configPath("mapping.yaml"));
  perceptive::FootholdConfig foothold = perceptive::loadFootholdConfig(perceptive::fuzz::configPath("foothold.yaml"));
};

const Setup& setup() {
  static const Setup s;
  return s;
}

double anyDouble(FuzzedDataProvider& in) {
  // Raw bit patterns half of the time (NaN, Inf, denormals, 1e300), small metric values otherwise.
  if (in.ConsumeBool()) {
    std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
    double d;
    static_assert(sizeof d == sizeof bits);
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  return in.ConsumeFloatingPointInRange<double>(-3.0, 3.0);
}

Eigen::Vector3d anyVector(FuzzedDataProvider& in) {
  const double x = anyDouble(in), y = anyDouble(in), z = anyDouble(in);
  return {x, y, z};
}

void checkMap(const GridMap& map) {
  const int h = map.layerIndex(ElevationMapping::kElevation);
  const int v = map.layerIndex(ElevationMapping::kVariance);
  const int score = map.layerIndex("score");
  const int nx = map.layerIndex("normal_x"), ny = map.layerIndex("normal_y"), nz = map.layerIndex("normal_z");
  FUZZ_CHECK(h >= 0 && v >= 0);
  for (int ix = 0; ix < map.sizeX(); ++ix) {
    for (int iy = 0; iy < map.sizeY(); ++iy) {
      const GridIndex i{ix, iy};
      const float e = map.at(h, i);
      FUZZ_CHECK(std::isnan(e) || std::isfinite(e));
      if (std::isfinite(e)) {
        const float var = map.at(v, i);
        FUZZ_CHECK(std::isfinite(var) && var > 0.0f);
      }
      if (score >= 0) {
        const float s = map.at(score, i);
        FUZZ_CHECK(std::isnan(s) || (s >= 0.0f && s <= 1.0f));
      }
      if (nx >= 0 && ny >= 0 && nz >= 0) {
        const float a = map.at(nx, i), b = map.at(ny, i), c = map.at(nz, i);
        if (!std::isnan(a) || !std::isnan(b) || !std::isnan(c)) {
          FUZZ_CHECK(std::isfinite(a) && std::isfinite(b) && std::isfinite(c));
          FUZZ_CHECK(std::abs(std::sqrt(a * a + b * b + c * c) - 1.0f) < 1e-3f && c >= 0.0f);
        }
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Setup& s = setup();
  FuzzedDataProvider in(data, size);
  ElevationMapping mapping(s.mapping);
  perceptive::TerrainLayers layers(mapping.map(), s.foothold, s.mapping.edge_sharpening, s.mapping.normals);

  std::vector<float> points;
  std::vector<Eigen::Vector3d> body;
  std::vector<BodyCapsule> capsules;
  double t = 0.0;
  for (int cloud = 0; cloud < 4 && in.remaining_bytes() > 0; ++cloud) {
    perceptive::PointCloudInput c;
    t += in.ConsumeBool() ? anyDouble(in) : 0.1;
    c.t_s = t;
    c.p_WS = anyVector(in);
    const double qw = anyDouble(in), qx = anyDouble(in), qy = anyDouble(in), qz = anyDouble(in);
    c.q_WS = Eigen::Quaterniond(qw, qx, qy, qz);
    body.resize(in.ConsumeIntegralInRange<std::size_t>(0, 8));
    for (auto& p : body) p = anyVector(in);
    capsules.resize(in.ConsumeIntegralInRange<std::size_t>(0, ElevationMapping::kMaxBodyCapsules + 2));
    for (auto& k : capsules) {
      k.a = anyVector(in);
      k.b = anyVector(in);
      k.radius = anyDouble(in);
    }
    c.p_W_body = body.data();
    c.num_body = body.size();
    c.body_capsules = capsules.data();
    c.num_body_capsules = capsules.size();
    if (in.ConsumeBool()) {
      const double x = anyDouble(in), y = anyDouble(in);
      mapping.recenter(Eigen::Vector2d(x, y));
    }
    const std::size_t n = in.ConsumeIntegralInRange<std::size_t>(0, 4096);
    points.clear();
    for (std::size_t k = 0; k < 3 * n && in.remaining_bytes() > 0; ++k) {
      points.push_back(in.ConsumeBool() ? static_cast<float>(anyDouble(in))
                                        : in.ConsumeFloatingPointInRange<float>(-4.0f, 4.0f));
    }
    points.resize(points.size() - points.size() % 3);
    c.points_S = points.empty() ? nullptr : points.data();
    c.num_points = points.size() / 3;

    const perceptive::ElevationUpdateStats st = mapping.update(c);
    FUZZ_CHECK(st.points == c.num_points);
    FUZZ_CHECK(st.used + st.rejected_invalid + st.rejected_range + st.rejected_body + st.off_map <= st.points);
    FUZZ_CHECK(std::isfinite(st.drift_correction_m));
    layers.compute(mapping.map());
    checkMap(mapping.map());
  }
  return 0;
}
