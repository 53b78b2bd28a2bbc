# What each library component (one per pipeline stage, see docs/architecture.md) uses: the stages beneath
# it and the dependency targets of cmake/PerceptiveDependencies.cmake (perceptive_dep::<name>).
#
# This file is the one table read by the build (src/CMakeLists.txt links perceptive_<stage> from it), by
# the include-layering test (test/common/tests.cmake writes it out for the script, which fails when a
# stage includes a stage it does not declare here) and, installed next to perceptiveConfig.cmake, by
# find_package(perceptive COMPONENTS ...), which looks up only the dependencies of the requested
# components and of the components they use.
#
#   PERCEPTIVE_STAGE_USES_<stage>          stages whose headers <stage> includes (all beneath it). Linked
#                                          PUBLIC: the stage's own headers include theirs.
#   PERCEPTIVE_STAGE_PUBLIC_DEPS_<stage>   dependencies that appear in the stage's public headers (Eigen).
#   PERCEPTIVE_STAGE_PRIVATE_DEPS_<stage>  dependencies used only by the stage's src/<stage>/*.cpp.
#
# Found by reading the includes of include/perceptive/<stage>/ and src/<stage>/. OpenCV is used by
# src/map/terrain_layers.cpp only, privately (no public header includes it).
include_guard(GLOBAL)

set(PERCEPTIVE_STAGE_USES_common "")
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_common "")
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_common "")

set(PERCEPTIVE_STAGE_USES_config common)
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_config eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_config yaml)      # yaml_reader.cpp

set(PERCEPTIVE_STAGE_USES_model common)
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_model eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_model urdfdom)    # robot_model_urdf.cpp

set(PERCEPTIVE_STAGE_USES_map common config)         # LatestValue (terrain_source.hpp); GridConfig (grid_map.hpp)
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_map eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_map opencv)       # terrain_layers.cpp: inpaint, Sobel, box filters

set(PERCEPTIVE_STAGE_USES_foothold common config model map)  # model: leg IK of the optional constraints
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_foothold eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_foothold "")

set(PERCEPTIVE_STAGE_USES_gait common config map)   # config: GaitPattern (config/gait_config.hpp)
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_gait eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_gait "")

set(PERCEPTIVE_STAGE_USES_planning common foothold) # foothold: defaultFootVector, eq. (3)
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_planning eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_planning ipopt)   # zmp_planner.cpp

set(PERCEPTIVE_STAGE_USES_control common config model map foothold gait planning)
set(PERCEPTIVE_STAGE_PUBLIC_DEPS_control eigen)
set(PERCEPTIVE_STAGE_PRIVATE_DEPS_control "")

# perceptive_stage_closure(<out_var> <stage>...): the given stages and every stage they use, transitively
# (unordered, no duplicates).
function(perceptive_stage_closure out_var)
  set(closure "")
  set(todo ${ARGN})
  while(todo)
    list(POP_FRONT todo stage)
    if(NOT stage IN_LIST closure)
      list(APPEND closure ${stage})
      list(APPEND todo ${PERCEPTIVE_STAGE_USES_${stage}})
    endif()
  endwhile()
  set(${out_var} ${closure} PARENT_SCOPE)
endfunction()

# perceptive_stage_dependencies(<out_var> <stage>...): every dependency (public and private) of the given
# stages and of the stages they use, transitively. Private ones count too: a static library passes them
# on to its consumers' link line.
function(perceptive_stage_dependencies out_var)
  perceptive_stage_closure(stages ${ARGN})
  set(deps "")
  foreach(stage IN LISTS stages)
    list(APPEND deps ${PERCEPTIVE_STAGE_PUBLIC_DEPS_${stage}} ${PERCEPTIVE_STAGE_PRIVATE_DEPS_${stage}})
  endforeach()
  list(REMOVE_DUPLICATES deps)
  set(${out_var} ${deps} PARENT_SCOPE)
endfunction()
