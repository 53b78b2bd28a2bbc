# Apps that use libperceptive: the simulator, the controller loop, the mapper, the trial launcher.
# They own the clock, the transport (LCM) and the threads; the library does none of these.
# Each app folder holds its own CMakeLists.txt.
file(GLOB app_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS app_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
