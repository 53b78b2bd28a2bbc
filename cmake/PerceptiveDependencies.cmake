# Library dependencies of libperceptive, each wrapped once in an imported target that can be created on
# its own: perceptive_find_dependency(<name>) finds one package and defines perceptive_dep::<name>, for
#   eigen    Eigen3 3.4 (Eigen3::Eigen)
#   urdfdom  urdfdom's model parser (urdfdom::urdfdom_model)
#   yaml     yaml-cpp
#   opencv   OpenCV core + imgproc + photo (cv::inpaint)
#   ipopt    Ipopt (libipopt.so alone, see below)
# cmake/PerceptiveComponents.cmake says which component needs which, so each is looked up only when a
# component being built (or, for consumers, requested) needs it.
#
# This file is used both by the build tree and, installed next to perceptiveConfig.cmake, by consumers of
# the installed package, so the Debian quirks below are handled in exactly one place:
#   * `pkg-config --libs ipopt` names -llapack/-lblas/-ldmumps_seq, absent unless their -dev packages are
#     installed. libipopt.so already records its own runtime dependencies, so we link libipopt.so alone.
#   * Ipopt's headers need -DHAVE_CSTDDEF (IpoptConfig.h otherwise fails to find <cstddef>).
#   * urdfdom's config exports per-library targets; we expose the model parser only.
include_guard(GLOBAL)
include(CMakeFindDependencyMacro)

# A macro, not a function: find_dependency() reports failure to an enclosing find_package() by setting
# variables and return()ing in the caller's scope, and the imported targets the packages define must be
# visible where this is called.
macro(perceptive_find_dependency perceptive_dep_name)
  if(NOT TARGET perceptive_dep::${perceptive_dep_name})
    if("${perceptive_dep_name}" STREQUAL "eigen")
      find_dependency(Eigen3 3.4 REQUIRED NO_MODULE)
      add_library(perceptive_dep::eigen INTERFACE IMPORTED)
      target_link_libraries(perceptive_dep::eigen INTERFACE Eigen3::Eigen)

    elseif("${perceptive_dep_name}" STREQUAL "urdfdom")
      find_dependency(urdfdom REQUIRED)
      add_library(perceptive_dep::urdfdom INTERFACE IMPORTED)
      target_link_libraries(perceptive_dep::urdfdom INTERFACE urdfdom::urdfdom_model)

    elseif("${perceptive_dep_name}" STREQUAL "yaml")
      find_dependency(yaml-cpp REQUIRED)
      add_library(perceptive_dep::yaml INTERFACE IMPORTED)
      if(TARGET yaml-cpp::yaml-cpp)
        target_link_libraries(perceptive_dep::yaml INTERFACE yaml-cpp::yaml-cpp)
      else()
        target_link_libraries(perceptive_dep::yaml INTERFACE yaml-cpp)
      endif()

    elseif("${perceptive_dep_name}" STREQUAL "opencv")
      find_dependency(OpenCV REQUIRED COMPONENTS core imgproc photo)
      add_library(perceptive_dep::opencv INTERFACE IMPORTED)
      target_link_libraries(perceptive_dep::opencv INTERFACE opencv_core opencv_imgproc opencv_photo)

    elseif("${perceptive_dep_name}" STREQUAL "ipopt")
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

    else()
      message(FATAL_ERROR "perceptive_find_dependency: unknown dependency '${perceptive_dep_name}' "
                          "(known: eigen urdfdom yaml opencv ipopt)")
    endif()
  endif()
endmacro()
