# Trial launcher: sim_anymal + perceptive_controller (+ elevation_mapper with --controller perceptive) in a
# private network namespace, one JSON report.
if(NOT TARGET perceptive_app_common)
  return()  # needs the config, model and control stages
endif()
# Fig. 5-style plots of a trial (trial_plot.hpp, OpenCV drawing); tests link it too.
# A strip of video frames for documents (video_strip.hpp, OpenCV videoio).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(run_trial_plot STATIC trial_plot.cpp video_strip.cpp)
target_include_directories(run_trial_plot PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(run_trial_plot PUBLIC perceptive_app_headers opencv_core PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio)
add_executable(run_trial main.cpp netns.cpp)
target_link_libraries(run_trial PRIVATE perceptive_app_common run_trial_plot)
# run_trial finds its children next to itself (../sim_anymal/sim_anymal, ../perceptive_controller/...,
# ../elevation_mapper/elevation_mapper):
# building it builds them.
# sim_anymal's folder is processed after this one, so look for its target once the whole tree is read.
add_dependencies(run_trial perceptive_controller)
function(perceptive_run_trial_sim_dependency)
  if(TARGET sim_anymal)
    add_dependencies(run_trial sim_anymal)
  endif()
  if(TARGET elevation_mapper)
    add_dependencies(run_trial elevation_mapper)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY "${PROJECT_SOURCE_DIR}" CALL perceptive_run_trial_sim_dependency)
