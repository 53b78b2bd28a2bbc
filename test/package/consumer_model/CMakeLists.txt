# A downstream project that needs only the robot model: find_package(perceptive COMPONENTS model) must
# look up Eigen and urdfdom only, so it configures on a machine without Ipopt, OpenCV or yaml-cpp
# (consumer_test.sh disables the latter two with CMAKE_DISABLE_FIND_PACKAGE_<name>).
cmake_minimum_required(VERSION 3.25)
project(perceptive_consumer_model LANGUAGES CXX)
find_package(perceptive 0.1 REQUIRED COMPONENTS model)
foreach(unwanted perceptive_dep::ipopt perceptive_dep::yaml perceptive_dep::opencv)
  if(TARGET ${unwanted})
    message(FATAL_ERROR "find_package(perceptive COMPONENTS model) defined ${unwanted}")
  endif()
endforeach()
if(NOT TARGET perceptive::model OR NOT TARGET perceptive_dep::urdfdom)
  message(FATAL_ERROR "find_package(perceptive COMPONENTS model) did not define perceptive::model and "
                      "perceptive_dep::urdfdom")
endif()
add_executable(consumer_model consumer_model.cpp)
target_link_libraries(consumer_model PRIVATE perceptive::model)
