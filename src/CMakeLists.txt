# libperceptive: one folder per pipeline stage (see docs/architecture.md). Sources are collected per
# folder of PERCEPTIVE_STAGES (root CMakeLists.txt).
set(PERCEPTIVE_SOURCES)
foreach(stage IN LISTS PERCEPTIVE_STAGES)
  file(GLOB stage_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp")
  list(APPEND PERCEPTIVE_SOURCES ${stage_sources})
endforeach()

add_library(perceptive ${PERCEPTIVE_SOURCES})
add_library(perceptive::perceptive ALIAS perceptive)
target_compile_features(perceptive PUBLIC cxx_std_17)
set_target_properties(perceptive PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET default
  EXPORT_NAME perceptive)
target_include_directories(perceptive PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Eigen types appear in the public headers; the others are implementation details of src/.
target_link_libraries(perceptive
  PUBLIC perceptive_dep::eigen
  PRIVATE perceptive_dep::urdfdom perceptive_dep::yaml perceptive_dep::opencv perceptive_dep::ipopt)
