# The study's carry-over across machines (scripts/study-state.sh): save, restore, never replace.
add_test(NAME study_state_round_trip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/study_state_test.sh ${CMAKE_SOURCE_DIR}/scripts/study-state.sh)
set_tests_properties(study_state_round_trip PROPERTIES LABELS fast TIMEOUT 60)

# The layers of docs/architecture.md: no include points up.
add_test(NAME layers_point_down COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(layers_point_down PROPERTIES LABELS fast TIMEOUT 30)

# `cmake --install` installs the binary and the docs; the installed binary says its version.
if(NOT TUMBLER_FAST_TIER_ONLY)
  add_test(NAME install_binary_and_docs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install_binary_and_docs PROPERTIES LABELS verify TIMEOUT 60)
endif()
