# libperceptive example: a downstream project running the foothold search (see README.md here).
cmake_minimum_required(VERSION 3.25)
project(perceptive_foothold_search_example LANGUAGES CXX)
find_package(perceptive 0.1 REQUIRED COMPONENTS foothold map)
find_package(OpenCV REQUIRED COMPONENTS imgcodecs)  # only to read the PNG
add_executable(foothold_search_example foothold_search_example.cpp)
target_link_libraries(foothold_search_example PRIVATE perceptive::foothold perceptive::map opencv_imgcodecs)
