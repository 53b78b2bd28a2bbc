# Installation: headers, library, CMake package (perceptiveConfig.cmake + version file) and perceptive.pc.
include(CMakePackageConfigHelpers)
set(PERCEPTIVE_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/perceptive")

install(TARGETS perceptive EXPORT perceptiveTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/perceptive" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT perceptiveTargets NAMESPACE perceptive:: DESTINATION ${PERCEPTIVE_CMAKE_DIR})

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/perceptiveConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/perceptiveConfig.cmake" INSTALL_DESTINATION ${PERCEPTIVE_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/perceptiveConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/perceptiveConfig.cmake"
  "${PROJECT_BINARY_DIR}/perceptiveConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/PerceptiveDependencies.cmake"
  DESTINATION ${PERCEPTIVE_CMAKE_DIR})

# pkg-config: Eigen is the only dependency visible in the public headers; the rest are private to the
# shared library (Requires.private keeps `pkg-config --static` complete).
set(PERCEPTIVE_PC_LIBS_PRIVATE "")
if(NOT BUILD_SHARED_LIBS)
  set(PERCEPTIVE_PC_LIBS_PRIVATE "-lipopt")
endif()
# The .pc file is relocatable: its prefix is computed from its own location (${pcfiledir}).
file(RELATIVE_PATH PERCEPTIVE_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file("${PROJECT_SOURCE_DIR}/cmake/perceptive.pc.in" "${PROJECT_BINARY_DIR}/perceptive.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/perceptive.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
