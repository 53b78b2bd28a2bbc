# Installation: headers, the component libraries, the CMake package (perceptiveConfig.cmake + version
# file, with COMPONENTS support) and pkg-config files (perceptive.pc for the whole library, one
# perceptive-<stage>.pc per component).
include(CMakePackageConfigHelpers)
set(PERCEPTIVE_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/perceptive")

list(TRANSFORM PERCEPTIVE_STAGES PREPEND perceptive_ OUTPUT_VARIABLE perceptive_component_targets)
install(TARGETS ${perceptive_component_targets} perceptive EXPORT perceptiveTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # include dirs: target_include_directories(INSTALL_INTERFACE)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/perceptive" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT perceptiveTargets NAMESPACE perceptive:: DESTINATION ${PERCEPTIVE_CMAKE_DIR})

# The config file learns which components this build installed (a developer subset installs fewer).
set(PERCEPTIVE_INSTALLED_COMPONENTS "${PERCEPTIVE_STAGES}")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/perceptiveConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/perceptiveConfig.cmake" INSTALL_DESTINATION ${PERCEPTIVE_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/perceptiveConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/perceptiveConfig.cmake"
  "${PROJECT_BINARY_DIR}/perceptiveConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/PerceptiveDependencies.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/PerceptiveComponents.cmake"
  DESTINATION ${PERCEPTIVE_CMAKE_DIR})

# pkg-config. Eigen is the only dependency visible in the public headers; the rest are private to the
# shared libraries (Requires.private keeps `pkg-config --static` complete). Ipopt has no usable .pc on
# Debian (see cmake/PerceptiveDependencies.cmake), so a static build names -lipopt in Libs.private.
# The .pc files are relocatable: the prefix is computed from their own location (${pcfiledir}).
file(RELATIVE_PATH PERCEPTIVE_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
set(perceptive_pc_name_eigen eigen3)
set(perceptive_pc_name_urdfdom urdfdom)
set(perceptive_pc_name_yaml yaml-cpp)
set(perceptive_pc_name_opencv opencv4)

# perceptive_pc_fields(<prefix> <stage>...): sets <prefix>_REQUIRES / _REQUIRES_PRIVATE / _LIBS_PRIVATE
# from the public and private dependencies of the given stages (not of the stages they use).
function(perceptive_pc_fields prefix)
  set(requires "")
  set(requires_private "")
  set(libs_private "")
  foreach(stage IN LISTS ARGN)
    foreach(dep IN LISTS PERCEPTIVE_STAGE_PUBLIC_DEPS_${stage})
      list(APPEND requires ${perceptive_pc_name_${dep}})
    endforeach()
    foreach(dep IN LISTS PERCEPTIVE_STAGE_PRIVATE_DEPS_${stage})
      if(dep STREQUAL "ipopt")
        if(NOT BUILD_SHARED_LIBS)
          list(APPEND libs_private -lipopt)
        endif()
      else()
        list(APPEND requires_private ${perceptive_pc_name_${dep}})
      endif()
    endforeach()
  endforeach()
  foreach(field requires requires_private libs_private)
    list(REMOVE_DUPLICATES ${field})
    string(TOUPPER "${field}" upper)
    string(REPLACE ";" " " value "${${field}}")
    set(${prefix}_${upper} "${value}" PARENT_SCOPE)
  endforeach()
endfunction()

# perceptive.pc: every component built. Libs lists the component libraries in a linkable order (each
# before the stages it uses, i.e. the stage order reversed); header-only components have no library.
set(PERCEPTIVE_PC_LIBS "")
set(perceptive_reverse_stages ${PERCEPTIVE_ALL_STAGES})
list(REVERSE perceptive_reverse_stages)
foreach(stage IN LISTS perceptive_reverse_stages)
  if(stage IN_LIST PERCEPTIVE_LIBRARY_COMPONENTS)
    string(APPEND PERCEPTIVE_PC_LIBS " -lperceptive_${stage}")
  endif()
endforeach()
string(STRIP "${PERCEPTIVE_PC_LIBS}" PERCEPTIVE_PC_LIBS)
perceptive_pc_fields(PERCEPTIVE_PC ${PERCEPTIVE_STAGES})
set(PERCEPTIVE_PC_NAME perceptive)
set(PERCEPTIVE_PC_DESCRIPTION "${PROJECT_DESCRIPTION}")
configure_file("${PROJECT_SOURCE_DIR}/cmake/perceptive.pc.in" "${PROJECT_BINARY_DIR}/perceptive.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/perceptive.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

# perceptive-<stage>.pc: one component; Requires names the components it uses, so pkg-config adds their
# libraries after its own.
foreach(stage IN LISTS PERCEPTIVE_STAGES)
  perceptive_pc_fields(PERCEPTIVE_PC ${stage})
  foreach(used IN LISTS PERCEPTIVE_STAGE_USES_${stage})
    string(APPEND PERCEPTIVE_PC_REQUIRES " perceptive-${used} = ${PROJECT_VERSION}")
  endforeach()
  string(STRIP "${PERCEPTIVE_PC_REQUIRES}" PERCEPTIVE_PC_REQUIRES)
  set(PERCEPTIVE_PC_LIBS "")
  if(stage IN_LIST PERCEPTIVE_LIBRARY_COMPONENTS)
    set(PERCEPTIVE_PC_LIBS "-lperceptive_${stage}")
  endif()
  set(PERCEPTIVE_PC_NAME perceptive-${stage})
  set(PERCEPTIVE_PC_DESCRIPTION "libperceptive component ${stage} (docs/architecture.md)")
  configure_file("${PROJECT_SOURCE_DIR}/cmake/perceptive.pc.in" "${PROJECT_BINARY_DIR}/perceptive-${stage}.pc"
                 @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/perceptive-${stage}.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
endforeach()
