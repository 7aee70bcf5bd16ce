add_library(verify
  src/report.cpp
  src/collision.cpp
  src/contact/contact_cases.cpp
  src/contact/binary.cpp
  src/contact/walls.cpp
  src/contact/oblique.cpp
  src/contact/energy.cpp
  src/contact/statics.cpp
  src/contact/hard_cases.cpp
  src/contact/convergence.cpp
)
target_include_directories(verify PUBLIC include)
target_link_libraries(verify PUBLIC dem_engine PRIVATE nlohmann_json::nlohmann_json tumbler_warnings)
# The reduced model's cases are listed in their own file, kept by that part.
include(reduced.cmake)
