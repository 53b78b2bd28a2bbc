// Tests of the simulated depth camera (apps/sim_anymal/depth_camera.hpp) against known geometry.
//
// The robot stands level (keyframe "standing") on the scene; every published point, transformed to W with
// the frame's own sensor pose (p_WP = p_WS + R_WS p_SP), must lie on a surface of the scene:
//  - flat ground: z_W = 0 within 5 σ_n for every point, where σ_n = σ(z)·|n·d_W| is the configured depth
//    noise σ(z) = a + b z² projected on the surface normal n (noise moves a point along its ray d, whose
//    optical z component is 1); the normalised residuals must have unit standard deviation within 20 %
//    and zero mean; with noise off, |z_W| < 1e-6 m (float points);
//  - a step (box 0.15 m high, front face at x = 1 m): each point on the lower plane, the step top or the
//    vertical face, again within 5 σ_n (or 1e-6 m noise-free).
// Independent references: the ray-plane intersection in closed form (pixel count in range), MuJoCo's own
// mj_ray for the ray caster, binomial statistics for the dropout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "alloc_counter.hpp"
#include "depth_camera.hpp"
#include "perceptive/common/errors.hpp"
#include "scene.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

const std::string kRepo = PERCEPTIVE_SOURCE_DIR;

// A user terrain file in a fresh directory (removed at the end of the test).
class TerrainFile {
 public:
  explicit TerrainFile(const std::string& body) {
    dir_ = fs::temp_directory_path() / ("sim_camera_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(dir_);
    path_ = dir_ / "terrain.xml";
    std::ofstream(path_) << "<mujoco model=\"test_terrain\">\n  <worldbody>\n" << body << "  </worldbody>\n</mujoco>\n";
  }
  ~TerrainFile() { fs::remove_all(dir_); }
  std::string path() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  fs::path dir_, path_;
};

SimScene flatScene() {
  SceneConfig c;
  c.kind = SceneConfig::Kind::kFlat;
  return loadScene(c, kRepo);
}

SimScene fileScene(const std::string& path) {
  SceneConfig c;
  c.kind = SceneConfig::Kind::kMjcf;
  c.mjcf = path;
  return loadScene(c, kRepo);
}

// Standing robot (keyframe joint angles) at the keyframe height, level, at the origin.
MjDataPtr standingData(const SimScene& s) {
  MjDataPtr d(mj_makeData(s.model.get()));
  const int key = mj_name2id(s.model.get(), mjOBJ_KEY, "standing");
  StartPose start;
  start.p_WB = Vector3d(0.0, 0.0, s.model->key_qpos[key * s.model->nq + 2]);
  setStartPose(*s.model, s.index, start, *d);
  return d;
}

DepthCameraConfig noiseFree(int w, int h) {
  DepthCameraConfig c;
  c.width = w;
  c.height = h;
  c.noise_a_m = 0.0;
  c.noise_b_per_m = 0.0;
  c.dropout_probability = 0.0;
  return c;
}

struct WorldPoint {
  Vector3d p_W;
  Vector3d d_W;  // ray direction with unit optical z
  double z_S;    // measured depth
};

std::vector<WorldPoint> toWorld(const DepthFrame& f) {
  const Matrix3d R_WS = f.q_WS.toRotationMatrix();
  std::vector<WorldPoint> out;
  for (const Eigen::Vector3f& p : f.points) {
    const Vector3d p_S = p.cast<double>();
    out.push_back({f.p_WS + R_WS * p_S, R_WS * (p_S / p_S.z()), p_S.z()});
  }
  return out;
}

TEST(SimCamera, SensorPoseIsTheTorsoSiteInOpticalConvention) {
  const SimScene s = flatScene();
  const MjDataPtr d = standingData(s);
  DepthCamera cam(*s.model, s.index, noiseFree(8, 6));
  Vector3d p_WS;
  Matrix3d R_WS;
  cam.sensorPose(*d, p_WS, R_WS);
  // Base level at the origin: site at its MJCF position; optical z = forward-down 30°, x = robot right,
  // y = down-forward (the image's "down").
  const double z0 = d->qpos[2];
  EXPECT_LT((p_WS - Vector3d(0.48373, 0.0175, z0 - 0.04195)).norm(), 1e-12);
  EXPECT_LT((R_WS.col(2) - Vector3d(std::cos(M_PI / 6), 0, -std::sin(M_PI / 6))).norm(), 1e-12);
  EXPECT_LT((R_WS.col(0) - Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((R_WS.col(1) - Vector3d(-std::sin(M_PI / 6), 0, -std::cos(M_PI / 6))).norm(), 1e-12);
  EXPECT_LT((R_WS.transpose() * R_WS - Matrix3d::Identity()).norm(), 1e-12);
}

TEST(SimCamera, RayCasterAgreesWithMujocoRay) {
  const SimScene s = fileScene(TerrainFile(R"(    <geom name="step" type="box" size="2 2 0.075" pos="3 0 0.075"/>
    <geom name="ball" type="sphere" size="0.2" pos="1.5 0.6 0.2"/>
    <geom name="post" type="cylinder" size="0.1 0.3" pos="1.2 -0.5 0.3"/>
)").path());
  const MjDataPtr d = standingData(s);
  // Terrain geoms are in group 0, robot geoms in 2 and 3: mj_ray with group 0 only is an independent
  // reference for castRay over the terrain.
  const mjtByte groups[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double p[3] = {0.5, 0.0, 0.5};
  int compared = 0;
  for (int i = 0; i < 400; ++i) {
    const double az = -0.8 + 1.6 * (i % 20) / 19.0;
    const double el = -0.05 - 1.2 * (i / 20) / 19.0;
    const double vec[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
    int g_ours = -2, g_mj = -2;
    const double t_ours = castRay(*s.model, *d, s.index.terrain_collision_geoms, p, vec, &g_ours);
    const double t_mj = mj_ray(s.model.get(), d.get(), p, vec, groups, 1, -1, &g_mj);
    ASSERT_GE(t_mj, 0.0);
    EXPECT_NEAR(t_ours, t_mj, 1e-12) << i;
    EXPECT_EQ(g_ours, g_mj) << i;
    ++compared;
  }
  EXPECT_EQ(compared, 400);
}

TEST(SimCamera, FootSpheresAreVisibleAndTheBaseShellsAreNot) {
  const SimScene s = flatScene();
  const MjDataPtr d = standingData(s);
  const double* c = d->geom_xpos + 3 * s.index.foot_geom[0];  // LF foot sphere centre
  const double p[3] = {c[0], c[1] + 1.0, c[2]};               // 1 m to its left, level
  const double vec[3] = {0.0, -1.0, 0.0};
  int hit = -1;
  const double t = castRay(*s.model, *d, s.index.camera_geoms, p, vec, &hit);
  EXPECT_EQ(hit, s.index.foot_geom[0]);
  EXPECT_NEAR(t, 1.0 - 0.03, 1e-12);
  // The camera sits inside the collision box base_face_front: from the site a ray straight forward
  // (level) sees nothing of the robot and nothing else (no terrain above the ground).
  const double* s_W = d->site_xpos + 3 * s.index.camera_site;
  const double fwd[3] = {1.0, 0.0, 0.0};
  EXPECT_EQ(castRay(*s.model, *d, s.index.camera_geoms, s_W, fwd, &hit), -1.0);
  EXPECT_EQ(hit, -1);
  for (int g : s.index.camera_geoms) {
    if (s.index.is_robot_geom[g]) {
      EXPECT_TRUE(g == s.index.foot_geom[0] || g == s.index.foot_geom[1] || g == s.index.foot_geom[2] ||
                  g == s.index.foot_geom[3]);
    }
  }
}

TEST(SimCamera, FlatGroundNoiseFreeMatchesClosedFormToMicrometres) {
  const SimScene s = flatScene();
  const MjDataPtr d = standingData(s);
  const DepthCameraConfig cfg = noiseFree(848, 480);
  DepthCamera cam(*s.model, s.index, cfg);
  DepthFrame f;
  cam.capture(*d, f);

  // Closed form: pixel ray d_W = R_WS d_S hits z = 0 at depth z = -p_z / d_W,z (d_S has unit z).
  Vector3d p_WS;
  Matrix3d R_WS;
  cam.sensorPose(*d, p_WS, R_WS);
  const double fx = 0.5 * cfg.width / std::tan(0.5 * cfg.hfov_deg * M_PI / 180);
  const double fy = 0.5 * cfg.height / std::tan(0.5 * cfg.vfov_deg * M_PI / 180);
  int expected_hits = 0, expected_in_range = 0;
  for (int v = 0; v < cfg.height; ++v) {
    for (int u = 0; u < cfg.width; ++u) {
      const Vector3d d_W = R_WS * Vector3d((u + 0.5 - 0.5 * cfg.width) / fx, (v + 0.5 - 0.5 * cfg.height) / fy, 1.0);
      if (d_W.z() >= 0.0) continue;
      ++expected_hits;
      const double z = -p_WS.z() / d_W.z();
      if (z >= cfg.min_range_m && z <= cfg.max_range_m) ++expected_in_range;
    }
  }
  EXPECT_EQ(f.num_hits, expected_hits);
  EXPECT_EQ(f.num_hits, 848 * 480);  // the top image row still looks 1° below the horizon
  EXPECT_EQ(static_cast<int>(f.points.size()), expected_in_range);
  EXPECT_EQ(f.num_dropped, 0);
  EXPECT_EQ(f.num_out_of_range + static_cast<int>(f.points.size()), f.num_hits);

  double max_err = 0.0;
  for (const WorldPoint& w : toWorld(f)) {
    max_err = std::max(max_err, std::abs(w.p_W.z()));
    EXPECT_GE(w.z_S, cfg.min_range_m - 1e-6);
    EXPECT_LE(w.z_S, cfg.max_range_m + 1e-6);
  }
  EXPECT_LT(max_err, 1e-6);
  std::printf("[ info ] 848x480 noise-free, range [%.1f, %.1f] m: %zu points of %d pixels (paper: 61 624); "
              "max |z_W| %.2e m\n",
              cfg.min_range_m, cfg.max_range_m, f.points.size(), cfg.width * cfg.height, max_err);
  ::testing::Test::RecordProperty("points_848x480", static_cast<int>(f.points.size()));
}

TEST(SimCamera, FlatGroundNoiseMatchesConfiguredSigma) {
  const SimScene s = flatScene();
  const MjDataPtr d = standingData(s);
  DepthCameraConfig cfg;  // defaults: a = 1 mm, b = 0.002 /m, 1 % dropout
  cfg.width = 848;
  cfg.height = 480;
  cfg.seed = 7;
  DepthCamera cam(*s.model, s.index, cfg);
  DepthFrame f;
  cam.capture(*d, f);
  ASSERT_GT(f.points.size(), 50000u);

  double sum = 0.0, sum2 = 0.0, max_abs = 0.0;
  for (const WorldPoint& w : toWorld(f)) {
    const double sigma_n = cam.noiseSigma(w.z_S) * std::abs(w.d_W.z());  // normal (0, 0, 1)
    const double r = w.p_W.z() / sigma_n;
    sum += r;
    sum2 += r * r;
    max_abs = std::max(max_abs, std::abs(r));
  }
  const double n = static_cast<double>(f.points.size());
  const double mean = sum / n;
  const double std_r = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(max_abs, 5.0);
  EXPECT_NEAR(std_r, 1.0, 0.2);
  EXPECT_LT(std::abs(mean), 5.0 / std::sqrt(n));
  std::printf("[ info ] 848x480 with noise: %zu points; normalised residual mean %.4f, std %.4f, max %.2f\n",
              f.points.size(), mean, std_r, max_abs);
  ::testing::Test::RecordProperty("points_848x480_noisy", static_cast<int>(f.points.size()));
}

// Residual of a point against the step scene, normalised by the noise projected on each surface's normal;
// the smallest over the surfaces whose extent holds the point (margin 1 cm for noise near the edges).
double stepResidual(const WorldPoint& w, double sigma, double x_face, double h) {
  const Vector3d& p = w.p_W;
  double best = std::numeric_limits<double>::infinity();
  const double m = 0.01;
  const auto consider = [&](double dist, const Vector3d& n) {
    const double s = sigma > 0.0 ? sigma * std::abs(n.dot(w.d_W)) : 1.0;
    best = std::min(best, std::abs(dist) / s);
  };
  if (p.x() <= x_face + m) consider(p.z(), Vector3d::UnitZ());                     // lower plane
  if (p.x() >= x_face - m) consider(p.z() - h, Vector3d::UnitZ());                 // step top
  if (p.z() >= -m && p.z() <= h + m) consider(p.x() - x_face, Vector3d::UnitX());  // vertical face
  return best;
}

TEST(SimCamera, StepPointsLieOnLowerPlaneTopOrFace) {
  constexpr double kFace = 1.0, kH = 0.15;
  TerrainFile file(R"(    <geom name="step" type="box" size="2 3 0.075" pos="3 0 0.075"/>
)");
  const SimScene s = fileScene(file.path());
  ASSERT_TRUE(s.floor_added);
  const MjDataPtr d = standingData(s);

  for (const bool noisy : {false, true}) {
    DepthCameraConfig cfg = noisy ? DepthCameraConfig{} : noiseFree(848, 480);
    cfg.width = 848;
    cfg.height = 480;
    DepthCamera cam(*s.model, s.index, cfg);
    DepthFrame f;
    cam.capture(*d, f);
    int on_lower = 0, on_top = 0, on_face = 0;
    double worst = 0.0;
    for (const WorldPoint& w : toWorld(f)) {
      const double sigma = noisy ? cam.noiseSigma(w.z_S) : 0.0;
      const double r = stepResidual(w, sigma, kFace, kH);
      worst = std::max(worst, r);
      if (noisy) {
        EXPECT_LT(r, 5.0) << w.p_W.transpose();
      } else {
        EXPECT_LT(r, 1e-6) << w.p_W.transpose();
      }
      if (std::abs(w.p_W.x() - kFace) < 1e-3 && w.p_W.z() > 1e-3 && w.p_W.z() < kH - 1e-3) ++on_face;
      else if (std::abs(w.p_W.z() - kH) < 0.01 && w.p_W.x() > kFace) ++on_top;
      else if (std::abs(w.p_W.z()) < 0.01 && w.p_W.x() < kFace) ++on_lower;
    }
    // All three surfaces are in view.
    EXPECT_GT(on_lower, 10000);
    EXPECT_GT(on_top, 10000);
    EXPECT_GT(on_face, 1000);
    std::printf("[ info ] step, %s: %zu points (lower %d, top %d, face %d); worst residual %.3g %s\n",
                noisy ? "noisy" : "noise-free", f.points.size(), on_lower, on_top, on_face, worst,
                noisy ? "sigma" : "m");
  }
}

TEST(SimCamera, DropoutFractionIsBinomial) {
  const SimScene s = flatScene();
  const MjDataPtr d = standingData(s);
  for (const double p : {0.01, 0.2}) {
    DepthCameraConfig cfg = noiseFree(424, 240);
    cfg.dropout_probability = p;
    cfg.seed = 11;
    DepthCamera cam(*s.model, s.index, cfg);
    DepthFrame f;
    long hits = 0, dropped = 0;
    for (int frame = 0; frame < 4; ++frame) {
      cam.capture(*d, f);
      hits += f.num_hits;
      dropped += f.num_dropped;
      EXPECT_EQ(f.num_dropped + f.num_out_of_range + static_cast<int>(f.points.size()), f.num_hits);
    }
    const double n = static_cast<double>(hits);
    EXPECT_NEAR(static_cast<double>(dropped), p * n, 5.0 * std::sqrt(n * p * (1 - p))) << "p = " << p;
  }
}

TEST(SimCamera, SameSeedSameFrameAndNoAllocationAfterWarmUp) {
  const SimScene s = flatScene();
  const MjDataPtr d = standingData(s);
  DepthCameraConfig cfg;
  cfg.seed = 3;
  DepthCamera a(*s.model, s.index, cfg), b(*s.model, s.index, cfg);
  DepthFrame fa, fb;
  a.capture(*d, fa);
  b.capture(*d, fb);
  ASSERT_EQ(fa.points.size(), fb.points.size());
  for (std::size_t i = 0; i < fa.points.size(); ++i) ASSERT_EQ(fa.points[i], fb.points[i]);
  {
    perceptive::test::AllocationCounter counter;
    a.capture(*d, fa);
    EXPECT_EQ(counter.count(), 0u);
  }
}

TEST(SimCamera, RejectsOutOfRangeParameters) {
  const SimScene s = flatScene();
  DepthCameraConfig cfg;
  cfg.width = 849;
  try {
    DepthCamera cam(*s.model, s.index, cfg);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "depth camera: parameter 'width': expected an integer in [1, 848], got 849");
  }
  cfg = DepthCameraConfig{};
  cfg.max_range_m = 0.2;
  EXPECT_THROW(DepthCamera(*s.model, s.index, cfg), ConfigError);
  cfg = DepthCameraConfig{};
  cfg.dropout_probability = 1.5;
  EXPECT_THROW(DepthCamera(*s.model, s.index, cfg), ConfigError);
}

}  // namespace
