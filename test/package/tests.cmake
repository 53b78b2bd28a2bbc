# Tests of the installed package and of the library's dependency boundary (label "package": they install
# and build outside the build tree, so the sanitizer CI job skips them).
add_test(NAME package.consumer_find_package_and_pkg_config
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_LIST_DIR}/consumer
          ${PROJECT_SOURCE_DIR})
set_tests_properties(package.consumer_find_package_and_pkg_config PROPERTIES LABELS package TIMEOUT 600)

# Meaningful only for the full library (a developer subset may not use urdfdom at all).
if("${PERCEPTIVE_STAGES}" STREQUAL "${PERCEPTIVE_ALL_STAGES}")
  add_test(NAME package.library_links_no_mujoco_no_lcm
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/ldd_test.sh $<TARGET_FILE:perceptive>)
  set_tests_properties(package.library_links_no_mujoco_no_lcm PROPERTIES LABELS package)
endif()
