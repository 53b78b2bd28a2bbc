# Dependencies of the apps and of the tests that need a simulator or a transport; never of the library.
#   perceptive_dep::mujoco  MuJoCo 2.2 (Debian's libmujoco-dev ships a CMake config).
#   perceptive_dep::lcm     LCM. Debian's lcm.pc lists glib, so `pkg-config lcm` fails without
#                           libglib2.0-dev; liblcm.so records its glib dependency itself, so we link it alone.
#   perceptive_dep::json    nlohmann-json 3 (header-only; Debian's nlohmann-json3-dev ships a CMake config):
#                           the apps' statistics, summaries and reports.
#   perceptive_dep::cli11   CLI11 2 (header-only; Debian's libcli11-dev ships a CMake config): the apps'
#                           command lines.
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

find_package(nlohmann_json 3.11 REQUIRED)
if(NOT TARGET perceptive_dep::json)
  add_library(perceptive_dep::json INTERFACE IMPORTED)
  target_link_libraries(perceptive_dep::json INTERFACE nlohmann_json::nlohmann_json)
endif()

find_package(CLI11 2.1 REQUIRED)
if(NOT TARGET perceptive_dep::cli11)
  add_library(perceptive_dep::cli11 INTERFACE IMPORTED)
  target_link_libraries(perceptive_dep::cli11 INTERFACE CLI11::CLI11)
endif()
