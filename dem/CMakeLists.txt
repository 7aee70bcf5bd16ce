add_library(dem
  src/contact_law.cpp
  src/particles.cpp
  src/walls.cpp
  src/cell_list.cpp
  src/simulation.cpp
)
target_include_directories(dem PUBLIC include)
target_link_libraries(dem PRIVATE tumbler_warnings)
