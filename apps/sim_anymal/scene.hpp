#pragma once
/// \file
/// Scene composition for the simulator: terrain (generated flat / slope / blocks, or a user MJCF file
/// holding terrain only) plus the robot models/anymal_c/anymal_c.xml, compiled by MuJoCo 2.2 into one
/// mjModel, and an index of the model's robot / terrain / sensor elements.
///
/// MuJoCo 2.2 has no model-editing API, so the scene is one MJCF text: a main file written to a fresh
/// temporary directory that `<include>`s the robot file and the terrain file by paths relative to that
/// directory (MuJoCo 2.2 prefixes every include and asset path with the main file's directory, even an
/// absolute one, so absolute paths fail; `../..` paths work). For a user file, `<compiler meshdir/texturedir>` point at
/// the user file's directory so that relative mesh/texture paths inside it still resolve. The temporary
/// directory is removed once the model is compiled.
///
/// Terrain conventions: generated terrain geoms are in geom group 0 with contype = conaffinity = 1 (they
/// collide with the robot's collision geoms, contype = conaffinity = 1). The robot file sets
/// `<compiler angle="radian">` for the whole model, so angles in a user terrain file are read in radians.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "perceptive/config/scenario_config.hpp"

namespace perceptive::sim {

/// Owning pointer of an mjModel (freed with mj_deleteModel).
struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;

/// Owning pointer of an mjData (freed with mj_deleteData).
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

/// Base start pose: position of the base origin in W [m] and yaw about world z [rad] (level base).
struct StartPose {
  Eigen::Vector3d p_WB = Eigen::Vector3d(0.0, 0.0, 0.56);
  double yaw = 0.0;
};

/// The MJCF texts of a composed scene (see composeScene).
struct ComposedScene {
  std::string main_xml;      ///< the main file: includes the robot and the terrain file, maybe a floor
  std::string terrain_xml;   ///< generated terrain file text; empty for a user file
  std::string terrain_file;  ///< absolute path of the user terrain file; empty for generated terrain
  /// The robot file's text with the keyframe `standing` extended by the terrain's qpos0 when the terrain
  /// has joints (free bodies such as loose bricks: MuJoCo 2.2 requires a keyframe to cover the whole
  /// qpos), written next to the main file as `robot.xml`; empty otherwise (the robot file is included).
  std::string robot_xml;
  bool floor_added = false;  ///< true if the main file adds the plane `sim_floor` at z = 0
};

/// Indices into a compiled scene model: which elements belong to the robot, which are terrain, and
/// where the robot's joints, actuators and sensors are. Built once (SceneIndex::build), read-only after.
struct SceneIndex {
  int base_body = -1;                    ///< body `base`
  /// qpos / qvel address of the robot's free joint `base_free` (position, quaternion w x y z / linear
  /// velocity in W, angular velocity in B). Not assumed 0: terrain may hold free bodies (loose bricks)
  /// before the robot.
  int base_qpos = -1;
  int base_dof = -1;
  std::array<int, 12> joint_qpos{};      ///< qpos address of joint j (order LF,RF,LH,RH x HAA,HFE,KFE)
  std::array<int, 12> joint_dof{};       ///< qvel address of joint j
  std::array<int, 12> actuator{};        ///< actuator id driving joint j
  std::array<int, 4> foot_geom{};        ///< collision sphere `<LEG>_foot`, order LF, RF, LH, RH
  std::array<double, 12> standing_q{};   ///< joint angles of the keyframe `standing` [rad]
  int camera_site = -1;                  ///< site `depth_camera` (same frame as the MuJoCo camera)
  int gyro_adr = -1;                     ///< sensordata address of `imu_gyro` (3)
  int accelerometer_adr = -1;            ///< sensordata address of `imu_accelerometer` (3)
  int imu_quat_adr = -1;                 ///< sensordata address of `imu_orientation` (4, w x y z)
  std::vector<char> is_robot_geom;       ///< (ngeom) 1 if the geom's body is in the robot's tree
  std::vector<int> terrain_collision_geoms;  ///< non-robot geoms with contype or conaffinity != 0
  /// What the depth camera sees: every visible non-robot geom (alpha of geom or material > 0, as in
  /// mj_ray) plus the four foot spheres; the robot's other geoms (collision shells, visuals) are not seen.
  std::vector<int> camera_geoms;

  /// Builds the index of a scene model holding anymal_c.xml.
  /// \throws ModelError if a body, joint, actuator, geom, site, sensor or the keyframe `standing` of
  ///   anymal_c.xml is missing or has an unexpected type.
  static SceneIndex build(const mjModel& m);
};

/// A compiled scene: the model, its index, and how it was composed.
struct SimScene {
  MjModelPtr model;
  SceneIndex index;
  bool floor_added = false;
  std::string description;  ///< e.g. "generator slope" or the user file path
};

/// One raised level of a stairs flight: a box from z = 0 to height_m over x ∈ [x0_m, x1_m] (the flight's
/// width in y, centred on y = 0), named as its geom.
struct StairLevel {
  std::string name;  ///< "stair_<k>": the level k·rise (k = 1..steps); "stair_top" for a down flight's top floor
  double x0_m = 0.0;
  double x1_m = 0.0;
  double height_m = 0.0;
};

/// The boxes of a stairs flight (StairsSceneParams in scenario_config.hpp), in order of increasing x; the
/// bottom floor is the ground plane and has no box. Their top faces are the flight's surfaceHeight().
std::vector<StairLevel> stairLevels(const StairsSceneParams& stairs);

/// Writes the MJCF text of the generated terrain of `scene` (any kind but kMjcf and the random families,
/// which drawScenario turns into kStairs / kBoxes first): a plane
/// `sim_floor` at z = 0 plus, for slope, the boxes `ramp_up`, `plateau`, `ramp_down` (top faces exactly on
/// the ramp / plateau surfaces, everything else below them), for blocks, boxes `block_<i>` with their base
/// on z = 0 (centres and heights uniform from std::mt19937(seed), drawn x, y, height per block), for
/// stairs, the boxes of stairLevels(); for beams, parkour and boxes, the TerrainBox list (beamBoxes(),
/// parkourBoxes(), SceneConfig::boxes): fixed boxes are world geoms named as the box, loose ones a body
/// "<name>_body" with a `<freejoint/>` "<name>_free" and the box geom of mass mass_kg and priority 1
/// (its friction, not the floor's, holds it on the ground), all with friction "<friction> 0.005 0.0001". The text is self-contained (builtin texture only), so it can be
/// written to a file and loaded again through `--scene` (kind kMjcf) with the same terrain geoms.
/// \throws ConfigError for kind kMjcf or a random family not drawn.
std::string generateTerrainXml(const SceneConfig& scene);

/// One line naming the terrain and its (drawn) parameters, lengths in m to 4 decimals, e.g.
/// "stairs down: 5 steps, rise 0.1251, tread 0.2521", "boxes: 29 (27 stepping stones), tops 0.1119..0.1467,
/// x -1..3.621", "beams up: 5, depth 0.12, pitch 0.24, tops 0.05..0.25", "file /path/terrain.xml".
std::string describeScene(const SceneConfig& scene);

/// Writes generateTerrainXml(scene) to `path` (a terrain file for `--scene` / kind kMjcf).
/// \throws ConfigError as generateTerrainXml, or if the file cannot be written (the message names it).
void writeTerrainFile(const SceneConfig& scene, const std::string& path);

/// A payload rigidly fixed to the base (issue #15's fault: 10 kg off-centre): a body without joints, with
/// the inertia of a uniform 0.2 m cube of `mass_kg` at `p_B` (base frame) and no geom (it neither collides
/// nor shows in the depth camera). mass_kg = 0: none.
struct Payload {
  double mass_kg = 0.0;
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();
};

/// Composes the scene's MJCF texts for a main file that will be written into the directory `main_dir`
/// (generated terrain goes next to it as `terrain.xml`). `robot_xml_path`: absolute path of anymal_c.xml.
/// For kind kMjcf,
/// `scene.mjcf` is resolved against `repo_dir` when relative; the user file is loaded alone once to find
/// out whether it holds a plane geom (then no floor is added) and whether it has joints (then robot_xml).
/// \throws ConfigError if the user file is missing, fails to compile on its own (MuJoCo's message is
///   quoted), or sets `<compiler angle="degree">` (the robot needs radians).
ComposedScene composeScene(const SceneConfig& scene, const std::string& repo_dir,
                           const std::string& robot_xml_path, const std::string& main_dir,
                           const Payload& payload = {});

/// Composes and compiles the scene: robot models/anymal_c/anymal_c.xml below `repo_dir`.
/// \throws ConfigError as composeScene, or if MuJoCo fails to compile the composed scene (message quoted);
///   ModelError from SceneIndex::build.
SimScene loadScene(const SceneConfig& scene, const std::string& repo_dir, const Payload& payload = {});

/// Sets qpos to the start pose (terrain free bodies stay at their qpos0): robot free joint at (p_WB, yaw about z, level), joints at the standing keyframe;
/// zeroes qvel, act, ctrl and xfrc_applied and runs mj_forward. `d` belongs to `m`.
void setStartPose(const mjModel& m, const SceneIndex& index, const StartPose& start, mjData& d);

/// Distance along the ray p + t·vec, t >= 0, to the nearest geom of `geoms` (positions taken from `d`,
/// so `d` must hold current kinematics), in units of |vec|; -1 if none is hit. Geom types: primitives via
/// mju_rayGeom, mesh via mj_rayMesh, height field via mj_rayHfield. If `hit_geom` is not null it receives
/// the geom hit (or -1). No allocation.
double castRay(const mjModel& m, const mjData& d, const std::vector<int>& geoms, const double p[3],
               const double vec[3], int* hit_geom = nullptr);

/// Height of the base origin above the terrain directly below it (vertical ray through the terrain
/// collision geoms, starting at the base origin) [m]; +infinity if no terrain is below.
double baseHeightAboveTerrain(const mjModel& m, const SceneIndex& index, const mjData& d);

}  // namespace perceptive::sim
