# Tests of the apps: LCM message types and channels (apps/msgs). memq:// only, never the network.
perceptive_add_test(apps/lcm_messages_test.cpp LCM)
# sim_anymal (apps/sim_anymal, library sim_anymal_core): depth camera, scene composition, watchdog and
# actuator law, trial monitor, in-process lockstep over memq://.
perceptive_add_test(apps/sim_camera_test.cpp MUJOCO LIBS sim_anymal_core)
# perceptive_controller loop (apps/common): stats, control tick, lockstep/real-time node over memq://, JSON.
if(TARGET perceptive_app_common)
  perceptive_add_test(apps/controller_loop_test.cpp LCM LIBS perceptive_app_common)
  # The real-time planner thread and its wall-clock deadline (apps/common/planner_thread.hpp).
  perceptive_add_test(apps/planner_thread_test.cpp LIBS perceptive_app_common)
endif()
perceptive_add_test(apps/sim_scene_test.cpp MUJOCO LIBS sim_anymal_core)
# Issue #13 scenes: the paper's scenes and the random families compiled in MuJoCo and measured with rays,
# loose bricks, written terrain files (sim_anymal --write-scene) loaded through --scene.
perceptive_add_test(apps/sim_scene_families_test.cpp MUJOCO LCM LIBS sim_anymal_core)
if(TARGET sim_anymal)
  target_compile_definitions(test_apps_sim_scene_families_test PRIVATE SIM_ANYMAL_EXE="$<TARGET_FILE:sim_anymal>")
  add_dependencies(test_apps_sim_scene_families_test sim_anymal)
endif()
perceptive_add_test(apps/sim_monitor_test.cpp LIBS sim_anymal_core)
perceptive_add_test(apps/sim_watchdog_test.cpp MUJOCO LIBS sim_anymal_core)
perceptive_add_test(apps/sim_lockstep_test.cpp MUJOCO LCM LIBS sim_anymal_core)
perceptive_add_test(apps/sim_realtime_test.cpp MUJOCO LCM LIBS sim_anymal_core)
# run_trial: sim + controller as LCM processes inside run_trial's private network namespace (integration).
if(TARGET perceptive_app_common)
  perceptive_add_test(apps/run_trial_integration_test.cpp LABEL integration LIBS perceptive_app_common)
  add_dependencies(test_apps_run_trial_integration_test run_trial)
endif()
# Trot (LocomotionController) through run_trial, lockstep flat 0.3 m/s for 10 s (integration; the CI trial).
if(TARGET perceptive_app_common AND TARGET run_trial AND TARGET sim_anymal AND TARGET perceptive_controller)
  perceptive_add_test(apps/trot_integration_test.cpp LABEL integration LIBS perceptive_app_common)
  add_dependencies(test_apps_trot_integration_test run_trial sim_anymal perceptive_controller)
  perceptive_add_test(apps/paper_scenes_closed_loop_test.cpp LABEL closed_loop LIBS perceptive_app_common)
  add_dependencies(test_apps_paper_scenes_closed_loop_test run_trial sim_anymal perceptive_controller elevation_mapper)
endif()
# The elevation map from the simulator's camera, in-process (apps/map_render/sim_mapping.hpp): accuracy
# against the scene's true heights while standing and trotting; map_render's pictures.
if(TARGET map_render_core)
  perceptive_add_test(apps/map_sim_accuracy_test.cpp MUJOCO LIBS map_render_core perceptive_app_common)
  perceptive_add_test(apps/map_render_test.cpp MUJOCO LIBS map_render_core)
  add_dependencies(test_apps_map_render_test map_render)
endif()
# The elevation map hand-off (apps/common/map_handoff.hpp, lcm_bounds.hpp) and the controller node's
# lockstep map synchronisation over memq:// (issue #11).
if(TARGET perceptive_app_common)
  perceptive_add_test(apps/map_handoff_test.cpp LCM LIBS perceptive_app_common)
endif()
# elevation_mapper's node: bound before decode, no allocation in the cloud hand-off, latest cloud wins,
# feet from the state's kinematics vs MuJoCo and not mapped (issue #11).
if(TARGET elevation_mapper_core AND TARGET sim_anymal_core)
  perceptive_add_test(apps/mapper_node_test.cpp MUJOCO LCM LIBS elevation_mapper_core sim_anymal_core)
endif()
# run_trial's diagnosis outputs (issue #13): --video, --plot, --lcm-log on a short blind trot, and the plot
# drawing (apps/run_trial/trial_plot.hpp) on a synthetic record.
if(TARGET perceptive_app_common AND TARGET run_trial_plot AND TARGET sim_anymal)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  perceptive_add_test(apps/run_trial_diagnosis_test.cpp LCM LABEL integration
                      LIBS perceptive_app_common run_trial_plot opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
  add_dependencies(test_apps_run_trial_diagnosis_test run_trial sim_anymal perceptive_controller)
endif()
# The controller's foothold debug output (apps/common/footholds_publisher.hpp): content and no allocation.
if(TARGET perceptive_app_common)
  perceptive_add_test(apps/footholds_publisher_test.cpp LCM LIBS perceptive_app_common)
endif()
# The campaign runner (apps/run_experiments, issue #14) on a fake run_trial (test/apps/fake_run_trial.sh):
# campaign files, records, CSV and table, resume after a kill, crashed/failed/hanging trials.
if(TARGET run_experiments_core)
  perceptive_add_test(apps/run_experiments_test.cpp LIBS run_experiments_core)
  add_dependencies(test_apps_run_experiments_test run_experiments)
endif()
# With the real run_trial (integration): --start-offset moves the scenario's start; the ci campaign run as
# two shards through GNU parallel and merged equals the single-process run.
if(TARGET run_experiments_core AND TARGET run_trial AND TARGET sim_anymal AND TARGET perceptive_controller)
  perceptive_add_test(apps/run_experiments_integration_test.cpp LABEL integration LIBS run_experiments_core)
  add_dependencies(test_apps_run_experiments_integration_test run_experiments run_trial sim_anymal
                   perceptive_controller elevation_mapper)
endif()
