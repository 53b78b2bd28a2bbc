# Campaign runner (issue #14): a campaign of run_trial trials from config/experiments/*.yaml, in parallel and
# resumable, summarised into trials.csv, table.md, summary.json and PNG plots; --list / --shard / --merge to
# run it on GNU parallel or a Slurm array.
if(NOT TARGET perceptive_app_common)
  return()  # needs the config stage (campaign files) and the apps' helpers
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# The campaign, its results and plots, and the process runner; the tests link it too.
add_library(run_experiments_core STATIC campaign.cpp results.cpp plots.cpp runner.cpp)
target_include_directories(run_experiments_core PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(run_experiments_core PUBLIC perceptive_app_common opencv_core PRIVATE opencv_imgproc opencv_imgcodecs)
add_executable(run_experiments main.cpp)
target_link_libraries(run_experiments PRIVATE run_experiments_core)
# It runs run_trial (../run_trial/run_trial): building it builds run_trial and run_trial's children.
add_dependencies(run_experiments run_trial)
