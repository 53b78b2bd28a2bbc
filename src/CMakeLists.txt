# libperceptive: one library component per pipeline stage (see docs/architecture.md), built from the
# folder src/<stage>/ for each stage of PERCEPTIVE_STAGES (root CMakeLists.txt):
#   perceptive_<stage>   exported as perceptive::<stage>; links PUBLIC the stages it uses and PRIVATE the
#                        dependencies its own sources use, both from cmake/PerceptiveComponents.cmake.
#                        A stage without .cpp files is an INTERFACE (header-only) library.
#   perceptive           exported as perceptive::perceptive: INTERFACE umbrella linking every component
#                        built, so `target_link_libraries(x perceptive::perceptive)` gets the whole library.
set(PERCEPTIVE_LIBRARY_COMPONENTS "")  # components with a library file, in stage order
foreach(stage IN LISTS PERCEPTIVE_STAGES)
  set(target perceptive_${stage})
  file(GLOB stage_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp")
  if(stage_sources)
    add_library(${target} ${stage_sources})
    set(public PUBLIC)
    set(private PRIVATE)
    list(APPEND PERCEPTIVE_LIBRARY_COMPONENTS ${stage})
    # INSTALL_RPATH $ORIGIN: an installed component finds the components it uses next to itself, so a
    # consumer linking only perceptive::model runs from any (relocated) prefix.
    set_target_properties(${target} PROPERTIES
      VERSION ${PROJECT_VERSION}
      SOVERSION ${PROJECT_VERSION_MAJOR}
      CXX_VISIBILITY_PRESET default
      INSTALL_RPATH "$ORIGIN")
  else()
    add_library(${target} INTERFACE)
    set(public INTERFACE)
    set(private INTERFACE)  # a header-only stage's dependencies are those of its headers
  endif()
  add_library(perceptive::${stage} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${stage})
  target_compile_features(${target} ${public} cxx_std_17)
  target_include_directories(${target} ${public}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(used IN LISTS PERCEPTIVE_STAGE_USES_${stage})
    target_link_libraries(${target} ${public} perceptive_${used})
  endforeach()
  foreach(dep IN LISTS PERCEPTIVE_STAGE_PUBLIC_DEPS_${stage})
    target_link_libraries(${target} ${public} perceptive_dep::${dep})
  endforeach()
  foreach(dep IN LISTS PERCEPTIVE_STAGE_PRIVATE_DEPS_${stage})
    target_link_libraries(${target} ${private} perceptive_dep::${dep})
  endforeach()
endforeach()
set(PERCEPTIVE_LIBRARY_COMPONENTS "${PERCEPTIVE_LIBRARY_COMPONENTS}" PARENT_SCOPE)

# The pruned foothold search must sum its terms to the same bits as the brute-force reference: no fused
# multiply-add contraction there (GCC contracts by default when the target has FMA, e.g. -march=native).
if(TARGET perceptive_foothold AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/foothold/foothold_optimizer.cpp
    TARGET_DIRECTORY perceptive_foothold PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
endif()

add_library(perceptive INTERFACE)
add_library(perceptive::perceptive ALIAS perceptive)
set_target_properties(perceptive PROPERTIES EXPORT_NAME perceptive)
list(TRANSFORM PERCEPTIVE_STAGES PREPEND perceptive_ OUTPUT_VARIABLE perceptive_components)
target_link_libraries(perceptive INTERFACE ${perceptive_components})
