# Tests of the installed package and of the library's dependency boundary (label "package": they install
# and build outside the build tree, so the sanitizer CI job skips them).
# consumer/ links perceptive::perceptive (find_package without COMPONENTS, then pkg-config perceptive);
# consumer_model/ asks for COMPONENTS model only and must neither need nor load Ipopt, OpenCV, yaml-cpp.
add_test(NAME package.consumer_find_package_and_pkg_config
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_LIST_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(package.consumer_find_package_and_pkg_config PROPERTIES LABELS package TIMEOUT 600)

# Meaningful only for the full library (a developer subset may not use urdfdom at all) built shared.
if("${PERCEPTIVE_STAGES}" STREQUAL "${PERCEPTIVE_ALL_STAGES}" AND BUILD_SHARED_LIBS)
  set(perceptive_component_files "")
  foreach(stage IN LISTS PERCEPTIVE_LIBRARY_COMPONENTS)
    list(APPEND perceptive_component_files $<TARGET_FILE:perceptive_${stage}>)
  endforeach()
  add_test(NAME package.library_links_no_mujoco_no_lcm
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/ldd_test.sh ${perceptive_component_files})
  set_tests_properties(package.library_links_no_mujoco_no_lcm PROPERTIES LABELS package)
endif()

# docs/examples/foothold_search built against the installed package and run on its PNG: four footholds.
add_test(NAME package.example_foothold_search
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/example_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.example_foothold_search PROPERTIES LABELS package TIMEOUT 600)
