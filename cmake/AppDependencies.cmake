# Dependencies of the apps and of the tests that need a simulator or a transport; never of the library.
#   perceptive_dep::mujoco  MuJoCo 2.2 (Debian's libmujoco-dev ships a CMake config).
#   perceptive_dep::lcm     LCM. Debian's lcm.pc lists glib, so `pkg-config lcm` fails without
#                           libglib2.0-dev; liblcm.so records its glib dependency itself, so we link it alone.
include_guard(GLOBAL)

find_package(mujoco 2.2 REQUIRED)
if(NOT TARGET perceptive_dep::mujoco)
  add_library(perceptive_dep::mujoco INTERFACE IMPORTED)
  target_link_libraries(perceptive_dep::mujoco INTERFACE mujoco::mujoco)
endif()

find_program(PERCEPTIVE_LCM_GEN lcm-gen REQUIRED DOC "lcm-gen (Debian package liblcm-bin)")
find_path(PERCEPTIVE_LCM_INCLUDE_DIR NAMES lcm/lcm-cpp.hpp DOC "Directory holding lcm/lcm-cpp.hpp")
find_library(PERCEPTIVE_LCM_LIBRARY NAMES lcm DOC "liblcm")
if(NOT PERCEPTIVE_LCM_INCLUDE_DIR OR NOT PERCEPTIVE_LCM_LIBRARY)
  message(FATAL_ERROR "LCM not found: install liblcm-dev (./setup.sh does).")
endif()
if(NOT TARGET perceptive_dep::lcm)
  add_library(perceptive_dep::lcm UNKNOWN IMPORTED)
  set_target_properties(perceptive_dep::lcm PROPERTIES
    IMPORTED_LOCATION "${PERCEPTIVE_LCM_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${PERCEPTIVE_LCM_INCLUDE_DIR}")
endif()
