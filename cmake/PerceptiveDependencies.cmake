# Library dependencies of libperceptive, each wrapped once in an imported target.
#
# This file is used both by the build tree and, installed next to perceptiveConfig.cmake, by consumers of
# the installed package, so the Debian quirks below are handled in exactly one place:
#   * `pkg-config --libs ipopt` names -llapack/-lblas/-ldmumps_seq, absent unless their -dev packages are
#     installed. libipopt.so already records its own runtime dependencies, so we link libipopt.so alone.
#   * Ipopt's headers need -DHAVE_CSTDDEF (IpoptConfig.h otherwise fails to find <cstddef>).
#   * urdfdom's config exports per-library targets; we expose the model parser only.
# Resulting targets: perceptive_dep::eigen, perceptive_dep::urdfdom, perceptive_dep::opencv,
#                    perceptive_dep::ipopt, perceptive_dep::yaml.
include_guard(GLOBAL)
include(CMakeFindDependencyMacro)

find_dependency(Eigen3 3.4 REQUIRED NO_MODULE)
find_dependency(urdfdom REQUIRED)
find_dependency(yaml-cpp REQUIRED)
find_dependency(OpenCV REQUIRED COMPONENTS core imgproc)

if(NOT TARGET perceptive_dep::eigen)
  add_library(perceptive_dep::eigen INTERFACE IMPORTED)
  target_link_libraries(perceptive_dep::eigen INTERFACE Eigen3::Eigen)
endif()

if(NOT TARGET perceptive_dep::urdfdom)
  add_library(perceptive_dep::urdfdom INTERFACE IMPORTED)
  target_link_libraries(perceptive_dep::urdfdom INTERFACE urdfdom::urdfdom_model)
endif()

if(NOT TARGET perceptive_dep::yaml)
  add_library(perceptive_dep::yaml INTERFACE IMPORTED)
  if(TARGET yaml-cpp::yaml-cpp)
    target_link_libraries(perceptive_dep::yaml INTERFACE yaml-cpp::yaml-cpp)
  else()
    target_link_libraries(perceptive_dep::yaml INTERFACE yaml-cpp)
  endif()
endif()

if(NOT TARGET perceptive_dep::opencv)
  add_library(perceptive_dep::opencv INTERFACE IMPORTED)
  target_link_libraries(perceptive_dep::opencv INTERFACE opencv_core opencv_imgproc)
endif()

if(NOT TARGET perceptive_dep::ipopt)
  find_path(PERCEPTIVE_IPOPT_INCLUDE_DIR NAMES IpTNLP.hpp PATH_SUFFIXES coin coin-or
            DOC "Directory holding Ipopt's IpTNLP.hpp")
  find_library(PERCEPTIVE_IPOPT_LIBRARY NAMES ipopt DOC "libipopt")
  if(NOT PERCEPTIVE_IPOPT_INCLUDE_DIR OR NOT PERCEPTIVE_IPOPT_LIBRARY)
    message(FATAL_ERROR "Ipopt not found (need IpTNLP.hpp and libipopt): install coinor-libipopt-dev "
                        "(./setup.sh does). Found include='${PERCEPTIVE_IPOPT_INCLUDE_DIR}' "
                        "lib='${PERCEPTIVE_IPOPT_LIBRARY}'.")
  endif()
  add_library(perceptive_dep::ipopt UNKNOWN IMPORTED)
  set_target_properties(perceptive_dep::ipopt PROPERTIES
    IMPORTED_LOCATION "${PERCEPTIVE_IPOPT_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${PERCEPTIVE_IPOPT_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "HAVE_CSTDDEF")
endif()
