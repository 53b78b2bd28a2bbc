perceptive_add_test(common/legs_test.cpp)
perceptive_add_test(common/latest_value_test.cpp)

# Stage layering: no file of a stage includes a later stage (order PERCEPTIVE_ALL_STAGES, passed from
# here) or a stage it does not declare in cmake/PerceptiveComponents.cmake (the uses file written below).
# Runs over the whole tree whatever the subset: the layering is a property of the sources.
set(perceptive_stage_uses "")
foreach(stage IN LISTS PERCEPTIVE_ALL_STAGES)
  list(JOIN PERCEPTIVE_STAGE_USES_${stage} " " uses)
  string(APPEND perceptive_stage_uses "${stage} ${uses}\n")
endforeach()
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/stage_uses.txt" CONTENT "${perceptive_stage_uses}")
add_test(NAME layering.include_order
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/include_layering_test.sh
          --uses ${CMAKE_CURRENT_BINARY_DIR}/stage_uses.txt ${PROJECT_SOURCE_DIR} ${PERCEPTIVE_ALL_STAGES})
# The check is not vacuous: on fixtures with an upward and an undeclared include it must fail.
add_test(NAME layering.include_order_self_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/include_layering_test.sh --self-test ${PERCEPTIVE_ALL_STAGES})
set_tests_properties(layering.include_order layering.include_order_self_test PROPERTIES LABELS unit)
