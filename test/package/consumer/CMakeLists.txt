# A downstream controller project linking the installed libperceptive.
cmake_minimum_required(VERSION 3.25)
project(perceptive_consumer LANGUAGES CXX)
find_package(perceptive 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE perceptive::perceptive)
