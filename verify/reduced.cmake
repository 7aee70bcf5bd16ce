# The reduced model's verification cases (tumbler verify reduced), kept by the reduced-model part.
target_sources(verify PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_support.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_conservation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_convergence.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_symmetry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_hard_cases.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_segregation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/reduced_speed.cpp
)
target_link_libraries(verify PUBLIC reduced)
