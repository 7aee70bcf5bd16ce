add_library(dem
  src/contact_law.cpp
  src/particles.cpp
  src/walls.cpp
  src/cell_list.cpp
  src/simulation.cpp
  src/simulation_forces.cpp
  src/simulation_order.cpp
  # the tumbler scene
  src/rough_wall.cpp
  src/filling.cpp
  src/scene.cpp
  src/analysis.cpp
  src/run.cpp
  src/combine.cpp
  src/drift.cpp
  src/bench.cpp
  src/median_interval.cpp
  src/lammps_dump.cpp
  src/observables.cpp
  src/compare_lammps.cpp
  # I/O: case files, provenance, run file, pictures
  src/case_reader.cpp
  src/case_file.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/provenance.cpp
  src/h5_util.cpp
  src/run_file.cpp
  src/run_file_reader.cpp
  src/xdmf.cpp
  src/png_io.cpp
  src/pictures.cpp
  src/plots.cpp
)
target_include_directories(dem PUBLIC include)
target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX PRIVATE tumbler_warnings tomlplusplus::tomlplusplus PNG::PNG)
if(TARGET HDF5::HDF5)
  target_link_libraries(dem PRIVATE HDF5::HDF5)
else()
  target_include_directories(dem SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(dem PRIVATE ${HDF5_C_LIBRARIES})
endif()

# Provenance (dem/provenance.hpp): regenerated on every build so the git revision is current.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _dem_config)
set(_dem_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_dem_config}} -std=c++${CMAKE_CXX_STANDARD}")
if(TUMBLER_FMA)
  string(APPEND _dem_flags " -ffp-contract=fast -fno-math-errno -fno-trapping-math")
else()
  string(APPEND _dem_flags " -ffp-contract=off -fno-math-errno -fno-trapping-math")
endif()
if(TUMBLER_ARCH)
  string(APPEND _dem_flags " -march=${TUMBLER_ARCH}")
endif()
if(TUMBLER_SANITIZE)
  string(APPEND _dem_flags " -fsanitize=address,undefined")
endif()
string(STRIP "${_dem_flags}" _dem_flags)
add_custom_target(dem_provenance
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/provenance.cpp "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}"
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" "-DFLAGS=${_dem_flags}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/provenance.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/provenance.cpp
  COMMENT "Recording build provenance" VERBATIM)
add_dependencies(dem dem_provenance)

# Averaged trajectories (paper Figs. 9, 10) beside the drift tracker.
target_sources(dem PRIVATE src/trajectories.cpp src/trajectory_output.cpp)
