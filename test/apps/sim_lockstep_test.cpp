// Lockstep smoke test of sim_anymal in one process over memq:// (never the network): the sim runner
// (apps/sim_anymal/sim_runner.hpp) and a tiny joint-PD responder on the same LCM instance. The
// responder answers every ROBOT_STATE with a JOINT_COMMAND (state_seq = seq) holding the standing pose
// for 2 s of simulated time: the base must stay within 3 cm of its standing height, every state must be
// answered in order, the point clouds must arrive at 6 Hz with the state's time stamps, and a second run
// must reproduce the first bit for bit. Without a responder the run ends with "controller_timeout".
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>
#include <perceptive_lcm/elevation_map_t.hpp>
#include <perceptive_lcm/imu_t.hpp>
#include <perceptive_lcm/joint_command_t.hpp>
#include <perceptive_lcm/point_cloud_t.hpp>
#include <perceptive_lcm/robot_state_t.hpp>

#include "channels.hpp"
#include "perceptive/common/errors.hpp"
#include "sim_runner.hpp"

namespace {

using namespace perceptive;
using namespace perceptive::sim;
namespace ch = perceptive::lcm_channels;

const std::string kRepo = PERCEPTIVE_SOURCE_DIR;
constexpr double kStandingZ = 0.5406096502978484;  // keyframe "standing"

struct Responder {
  lcm::LCM* lcm = nullptr;
  std::array<double, 12> q_ref{};
  std::vector<double> z;
  std::vector<std::int64_t> seqs;
  std::vector<std::int64_t> state_utimes;
  std::vector<std::int64_t> cloud_utimes;
  std::vector<int> cloud_sizes;
  perceptive_lcm::imu_t last_imu{};
  perceptive_lcm::robot_state_t last_state{};
  void onState(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::robot_state_t* s) {
    z.push_back(s->p_WB[2]);
    seqs.push_back(s->seq);
    state_utimes.push_back(s->utime);
    last_state = *s;
    perceptive_lcm::joint_command_t c{};
    c.utime = s->utime;
    c.state_seq = s->seq;
    c.mode = perceptive_lcm::joint_command_t::MODE_TORQUE;
    for (int j = 0; j < 12; ++j) {
      c.q_des[j] = q_ref[static_cast<std::size_t>(j)];
      c.kp[j] = 400.0;
      c.kd[j] = 10.0;
    }
    lcm->publish(ch::JOINT_COMMAND, &c);
  }
  void onImu(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::imu_t* m) { last_imu = *m; }
  void onCloud(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::point_cloud_t* m) {
    cloud_utimes.push_back(m->utime);
    EXPECT_EQ(m->num_values % 3, 0);
    EXPECT_EQ(m->xyz.size(), static_cast<std::size_t>(m->num_values));
    cloud_sizes.push_back(m->num_values / 3);
  }
};

struct StandRun {
  RunSummary summary;
  Responder responder;
  perceptive_lcm::robot_state_t final_state{};
};

StandRun runStand(bool with_responder, double lockstep_timeout_s = 5.0) {
  SceneConfig flat;
  StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, kStandingZ);
  SimCoreConfig core_cfg;
  core_cfg.watchdog_enabled = false;
  SimCore core(loadScene(flat, kRepo), start, core_cfg);
  RunConfig run;
  run.lockstep = true;
  run.lockstep_timeout_s = lockstep_timeout_s;
  run.start = start;
  run.camera.seed = 5;
  run.monitor.start_xy = start.p_WB.head<2>();
  run.monitor.goal_xy = Eigen::Vector2d(5.0, 0.0);
  run.monitor.duration_s = 2.0;

  lcm::LCM lcm("memq://");
  EXPECT_TRUE(lcm.good());
  StandRun out;
  out.responder.lcm = &lcm;
  out.responder.q_ref = core.index().standing_q;
  std::vector<lcm::Subscription*> subs;
  if (with_responder) {
    subs.push_back(lcm.subscribe(ch::ROBOT_STATE, &Responder::onState, &out.responder));
    subs.push_back(lcm.subscribe(ch::IMU, &Responder::onImu, &out.responder));
    subs.push_back(lcm.subscribe(ch::POINT_CLOUD, &Responder::onCloud, &out.responder));
  }
  out.summary = runSimulation(core, lcm, run);
  // Deliver what is still queued (the last state's cloud, if any).
  while (lcm.handleTimeout(0) > 0) {
  }
  core.fillRobotState(out.final_state);
  for (auto* s : subs) lcm.unsubscribe(s);
  return out;
}

TEST(SimLockstep, PdResponderHoldsStandingHeightForTwoSeconds) {
  const StandRun r = runStand(true);
  const RunSummary& s = r.summary;
  EXPECT_EQ(s.outcome, Outcome::kTimeout);
  EXPECT_EQ(s.failure_reason, "timeout");
  EXPECT_EQ(s.ticks, 800);
  EXPECT_DOUBLE_EQ(s.sim_time_s, 2.0);
  // States 0..799 published and answered in order (state 800 ends the run before publishing).
  ASSERT_EQ(r.responder.seqs.size(), 800u);
  for (std::size_t k = 0; k < r.responder.seqs.size(); ++k) {
    ASSERT_EQ(r.responder.seqs[k], static_cast<std::int64_t>(k));
    ASSERT_EQ(r.responder.state_utimes[k], static_cast<std::int64_t>(2500 * k));
  }
  double z_min = 1.0, z_max = 0.0;
  for (const double z : r.responder.z) {
    z_min = std::min(z_min, z);
    z_max = std::max(z_max, z);
  }
  EXPECT_GT(z_min, kStandingZ - 0.03);
  EXPECT_LT(z_max, kStandingZ + 0.03);
  EXPECT_NEAR(s.final_base.z(), kStandingZ, 0.03);
  EXPECT_LT(s.distance_m, 0.005);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(r.final_state.contact[leg]) << leg;
  // IMU at rest: specific force +g along z.
  EXPECT_NEAR(r.responder.last_imu.a_I[2], 9.81, 0.05);
  // Camera: 6 Hz from t = 0 -> frames at k/6 s for k = 0..11 (t < 2 s), stamped with the state time.
  EXPECT_EQ(s.camera_frames, 12);
  ASSERT_EQ(r.responder.cloud_utimes.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) {
    const double t = r.responder.cloud_utimes[i] * 1e-6;
    EXPECT_GE(t + 1e-9, static_cast<double>(i) / 6.0);
    EXPECT_LT(t, static_cast<double>(i) / 6.0 + 0.0025);
    EXPECT_GT(r.responder.cloud_sizes[i], 50000) << i;  // 424 x 240 on flat ground
  }
  EXPECT_EQ(s.mujoco_warnings, 0) << s.mujoco_warning_text;
  // The robot starts standing with all four feet down and never lifts one: no walking phase.
  EXPECT_FALSE(s.walk_start_s.has_value());
  EXPECT_FALSE(s.mean_velocity_mps.has_value());
  EXPECT_NEAR(s.mean_velocity_overall_mps, s.distance_m / 2.0, 1e-12);
  const app::Json json = app::Json::parse(summaryJson(s).dump(2));  // through text, as run_trial reads it
  EXPECT_EQ(json.at("success"), false);
  EXPECT_EQ(json.at("outcome"), "timeout");
  EXPECT_EQ(json.at("time_mode"), "lockstep");
  EXPECT_EQ(json.at("camera_frames"), 12);
  EXPECT_EQ(json.at("start"), app::Json::array({0.0, 0.0, kStandingZ, 0.0})) << json.dump();
  EXPECT_TRUE(json.at("mean_velocity_mps").is_null());
  EXPECT_TRUE(json.at("walk_start_s").is_null());
  EXPECT_TRUE(json.at("realtime_overruns").is_null());  // lockstep: no deadline
  EXPECT_EQ(json.at("mean_velocity_overall_mps").get<double>(), s.mean_velocity_overall_mps);
  std::printf("[ info ] lockstep stand 2 s: base z in [%.4f, %.4f] (standing %.4f), wall %.2f s\n", z_min, z_max,
              kStandingZ, s.wall_time_s);

  // Deterministic: a second run gives the same trajectory bit for bit.
  const StandRun r2 = runStand(true);
  ASSERT_EQ(r2.responder.z.size(), r.responder.z.size());
  for (std::size_t k = 0; k < r.responder.z.size(); ++k) ASSERT_EQ(r2.responder.z[k], r.responder.z[k]) << k;
  EXPECT_EQ(r2.responder.cloud_sizes, r.responder.cloud_sizes);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(r2.final_state.q[j], r.final_state.q[j]);
}

TEST(SimLockstep, NoControllerEndsWithControllerTimeout) {
  const StandRun r = runStand(false, 0.05);
  EXPECT_EQ(r.summary.outcome, Outcome::kControllerTimeout);
  EXPECT_EQ(r.summary.failure_reason, "controller_timeout");
  EXPECT_EQ(r.summary.ticks, 0);
  EXPECT_GE(r.summary.wall_time_s, 0.05);
  EXPECT_EQ(summaryJson(r.summary).at("outcome"), "controller_timeout");
}

// The robot's joints are only damped (MODE_DAMPING answers): it sinks onto a bump under the front of its
// base (not under the base origin, so the base-height rule does not fire first) and the run ends with a
// fall naming the robot geom that touched the terrain.
struct Damper {
  lcm::LCM* lcm = nullptr;
  void onState(const lcm::ReceiveBuffer*, const std::string&, const perceptive_lcm::robot_state_t* s) {
    perceptive_lcm::joint_command_t c{};
    c.state_seq = s->seq;
    c.mode = perceptive_lcm::joint_command_t::MODE_DAMPING;
    for (int j = 0; j < 12; ++j) c.kd[j] = 5.0;
    lcm->publish(ch::JOINT_COMMAND, &c);
  }
};

TEST(SimLockstep, BodyContactWithTerrainEndsTheRunAsFall) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sim_lockstep_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bump.xml") << R"(<mujoco><worldbody>
  <geom name="bump" type="box" size="0.08 0.08 0.2" pos="0.47 0 0.2"/>
</worldbody></mujoco>)";
  SceneConfig scene;
  scene.kind = SceneConfig::Kind::kMjcf;
  scene.mjcf = (dir / "bump.xml").string();
  StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, kStandingZ);
  SimCoreConfig core_cfg;
  core_cfg.watchdog_enabled = false;
  SimCore core(loadScene(scene, kRepo), start, core_cfg);
  fs::remove_all(dir);
  ASSERT_TRUE(core.scene().floor_added);
  RunConfig run;
  run.camera_enabled = false;
  run.start = start;
  run.monitor.start_xy = start.p_WB.head<2>();
  run.monitor.goal_xy = Eigen::Vector2d(5.0, 0.0);
  run.monitor.duration_s = 3.0;
  lcm::LCM lcm("memq://");
  Damper damper{&lcm};
  auto* sub = lcm.subscribe(ch::ROBOT_STATE, &Damper::onState, &damper);
  const RunSummary s = runSimulation(core, lcm, run);
  lcm.unsubscribe(sub);
  EXPECT_EQ(s.outcome, Outcome::kFall);
  EXPECT_EQ(s.failure_reason.rfind("body_contact:base_face_front", 0), 0u) << s.failure_reason;
  EXPECT_LT(s.sim_time_s, 3.0);
  EXPECT_GT(core.heightAboveTerrain(), 0.25);  // the base-height rule did not end it
  const int g = core.bodyContactGeom();
  ASSERT_GE(g, 0);
  EXPECT_EQ(s.failure_reason, std::string("body_contact:") + mj_id2name(&core.model(), mjOBJ_GEOM, g));
  // The summary says what touched what and where: the base's front face on the bump's top (z = 0.4), in
  // the bump's footprint; and where the feet were (on the floor).
  ASSERT_TRUE(s.failure_contact.has_value());
  EXPECT_EQ("body_contact:" + s.failure_contact->robot_geom, s.failure_reason);
  EXPECT_EQ(s.failure_contact->other_geom, "bump");
  EXPECT_NEAR(s.failure_contact->p_W.z(), 0.4, 0.01);
  EXPECT_LE(std::abs(s.failure_contact->p_W.x() - 0.47), 0.08 + 1e-3);
  for (const Eigen::Vector3d& foot : s.failure_contact->p_W_feet) EXPECT_LT(foot.z(), 0.1);
  EXPECT_GE(s.failure_contact->depth_m, 0.0);
  EXPECT_LT(s.failure_contact->depth_m, 0.05);
  EXPECT_EQ(s.failure_contact->foot_depth_m, -1.0);  // the base has no foot
  EXPECT_EQ(s.camera_frames, 0);
  std::printf("[ info ] damped robot: %s (%s) at t = %.4f s\n", outcomeName(s.outcome), s.failure_reason.c_str(),
              s.sim_time_s);
}

// A shank adapter contact where the adapter lies inside its own foot sphere (the terrain has gone into the
// foot that deep): the contact names the adapter, its depth, and how deep the same leg's foot is in the
// same geom. Without a foot on that geom (the base on the bump above) foot_depth_m is -1. With
// contacts_inside_feet_are_foot_contacts the contact is the foot's: no body contact.
TEST(SimLockstep, BodyContactReportsItsDepthAndTheSameLegsFootDepth) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sim_lockstep_depth_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, kStandingZ);
  SimCoreConfig core_cfg;
  core_cfg.watchdog_enabled = false;
  // A point 1.5 cm up the LF adapter's axis from its foot sphere's centre: inside the sphere (radius 3 cm)
  // and inside the adapter (radius 1.75 cm, its end 0.55 cm above the centre).
  Eigen::Vector3d probe;
  {
    const SimCore flat(loadScene(SceneConfig{}, kRepo), start, core_cfg);
    const mjModel& m = flat.model();
    const int foot = mj_name2id(&m, mjOBJ_GEOM, "LF_foot"), adapter = mj_name2id(&m, mjOBJ_GEOM, "LF_shank_adapter");
    ASSERT_GE(foot, 0);
    ASSERT_GE(adapter, 0);
    const mjData& d = flat.data();
    const Eigen::Vector3d axis(d.geom_xmat[9 * adapter + 2], d.geom_xmat[9 * adapter + 5], d.geom_xmat[9 * adapter + 8]);
    probe = Eigen::Map<const Eigen::Vector3d>(d.geom_xpos + 3 * foot) + 0.015 * axis;
  }
  char pos[96];
  std::snprintf(pos, sizeof pos, "%.6f %.6f %.6f", probe.x(), probe.y(), probe.z());
  std::ofstream(dir / "probe.xml") << "<mujoco><worldbody><geom name=\"probe\" type=\"box\" size=\"0.004 0.004 0.004\" pos=\""
                                   << pos << "\"/></worldbody></mujoco>";
  SceneConfig scene;
  scene.kind = SceneConfig::Kind::kMjcf;
  scene.mjcf = (dir / "probe.xml").string();
  const SimCore core(loadScene(scene, kRepo), start, core_cfg);
  SimCoreConfig inside_cfg = core_cfg;
  inside_cfg.contacts_inside_feet_are_foot_contacts = true;  // the optional criterion: left to the foot
  const SimCore inside(loadScene(scene, kRepo), start, inside_cfg);
  fs::remove_all(dir);
  EXPECT_EQ(inside.bodyContact().robot_geom, -1);
  const SimCore::BodyContact c = core.bodyContact();
  ASSERT_GE(c.robot_geom, 0);
  EXPECT_STREQ(mj_id2name(&core.model(), mjOBJ_GEOM, c.robot_geom), "LF_shank_adapter");
  EXPECT_STREQ(mj_id2name(&core.model(), mjOBJ_GEOM, c.other_geom), "probe");
  // The 8 mm cube sits on the adapter's axis (1.75 cm from its surface) and 1.5 cm inside the foot's surface.
  EXPECT_GT(c.depth_m, 0.0);
  EXPECT_GT(c.foot_depth_m, 0.01);
  EXPECT_GT(c.foot_depth_m, c.depth_m);
  std::printf("[ info ] probe inside the LF foot: adapter depth %.4f m, foot depth %.4f m\n", c.depth_m, c.foot_depth_m);
}

// ---- map synchronisation (issue #11) ----

// Answers states with PD commands (Responder) and, if `answer_maps`, each cloud with an (empty)
// elevation map stamped with the cloud's capture time, as the mapper would; records map_utime per state.
struct MapResponder {
  Responder pd;
  bool answer_maps = true;
  std::vector<std::int64_t> map_utimes;  // robot_state_t.map_utime per state
  void onState(const lcm::ReceiveBuffer* b, const std::string& c, const perceptive_lcm::robot_state_t* s) {
    map_utimes.push_back(s->map_utime);
    pd.onState(b, c, s);
  }
  void onCloud(const lcm::ReceiveBuffer* b, const std::string& c, const perceptive_lcm::point_cloud_t* m) {
    pd.onCloud(b, c, m);
    if (!answer_maps) return;
    perceptive_lcm::elevation_map_t map{};
    map.utime = m->utime;
    pd.lcm->publish(ch::ELEVATION_MAP, &map);
  }
};

RunSummary runMapSync(MapResponder& responder, double duration_s, double map_timeout_s) {
  StartPose start;
  start.p_WB = Eigen::Vector3d(0.0, 0.0, kStandingZ);
  SimCoreConfig core_cfg;
  core_cfg.watchdog_enabled = false;
  SimCore core(loadScene(SceneConfig{}, kRepo), start, core_cfg);
  RunConfig run;
  run.start = start;
  run.camera.width = 64;  // small frames: the test is about timing, not points
  run.camera.height = 48;
  run.monitor.start_xy = start.p_WB.head<2>();
  run.monitor.goal_xy = Eigen::Vector2d(5.0, 0.0);
  run.monitor.duration_s = duration_s;
  run.map_sync = true;
  run.map_latency_s = 0.03;
  run.map_timeout_s = map_timeout_s;
  lcm::LCM lcm("memq://");
  responder.pd.lcm = &lcm;
  responder.pd.q_ref = core.index().standing_q;
  auto* a = lcm.subscribe(ch::ROBOT_STATE, &MapResponder::onState, &responder);
  auto* b = lcm.subscribe(ch::POINT_CLOUD, &MapResponder::onCloud, &responder);
  const RunSummary s = runSimulation(core, lcm, run);
  lcm.unsubscribe(a);
  lcm.unsubscribe(b);
  return s;
}

// With the maps answered, state k carries the capture time of the newest cloud whose capture tick + 12
// (30 ms of 2.5 ms ticks) is <= k, else -1: the controller switches maps at the same tick in every run.
TEST(SimLockstepMapSync, StatesAnnounceEachMapExactlyTheLatencyAfterItsCloud) {
  MapResponder r;
  const RunSummary s = runMapSync(r, 1.0, 2.0);
  ASSERT_EQ(s.outcome, Outcome::kTimeout);
  ASSERT_EQ(r.map_utimes.size(), 400u);
  ASSERT_EQ(r.pd.cloud_utimes.size(), 6u);  // clouds at ticks 0, 67, 134, 200, 267, 334
  for (std::size_t k = 0; k < r.map_utimes.size(); ++k) {
    std::int64_t expected = -1;
    for (const std::int64_t c : r.pd.cloud_utimes) {
      if (static_cast<std::int64_t>(k) * 2500 >= c + 30000) expected = c;
    }
    ASSERT_EQ(r.map_utimes[k], expected) << "state " << k;
  }
  EXPECT_EQ(r.map_utimes[11], -1);
  EXPECT_EQ(r.map_utimes[12], 0);
  EXPECT_EQ(r.map_utimes[67 + 11], 0);
  EXPECT_EQ(r.map_utimes[67 + 12], r.pd.cloud_utimes[1]);
  EXPECT_EQ(s.clouds_published, 6);
  EXPECT_EQ(s.maps_received, 6);
  EXPECT_EQ(s.maps_synced, 6);
  EXPECT_EQ(s.maps_missed, 0);
  const app::Json j = summaryJson(s);
  EXPECT_EQ(j.at("map_sync").at("synced"), 6);
  EXPECT_EQ(j.at("clouds_published"), 6);
}

// No mapper: each map is waited for map_timeout_s, counted missed, and the run goes on to its end with
// map_utime = -1 throughout (it never hangs).
TEST(SimLockstepMapSync, MapsThatNeverComeAreCountedAndTheRunGoesOn) {
  MapResponder r;
  r.answer_maps = false;
  const RunSummary s = runMapSync(r, 0.5, 0.02);
  EXPECT_EQ(s.outcome, Outcome::kTimeout);
  EXPECT_EQ(s.failure_reason, "timeout");
  EXPECT_EQ(s.ticks, 200);
  EXPECT_EQ(s.clouds_published, 3);  // ticks 0, 67, 134
  EXPECT_EQ(s.maps_missed, 3);
  EXPECT_EQ(s.maps_synced, 0);
  EXPECT_GE(s.wall_time_s, 3 * 0.02);
  for (const std::int64_t m : r.map_utimes) ASSERT_EQ(m, -1);
}

TEST(SimLockstepMapSync, LatencyMustBeBelowTheCameraPeriodAndTimeoutPositive) {
  RunConfig run;
  run.map_sync = true;
  run.map_latency_s = 1.0 / 6.0;
  EXPECT_THROW(checkMapSync(run), ConfigError);
  run.map_latency_s = 0.03;
  run.map_timeout_s = 0.0;
  EXPECT_THROW(checkMapSync(run), ConfigError);
  run.map_timeout_s = 2.0;
  EXPECT_NO_THROW(checkMapSync(run));
  run.map_sync = false;
  run.map_latency_s = 1.0;  // not checked when off
  EXPECT_NO_THROW(checkMapSync(run));
}

}  // namespace
