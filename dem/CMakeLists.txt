# The DEM in layers; each arrow points down, and a layer sees only the headers of the layers it
# links (every layer's headers live under its own include/ folder):
#   peers    -> tumbler                    LAMMPS readers, the comparison with LAMMPS
#   tumbler  -> io, analysis               the case, filling, rough wall, scene, the run driver
#   io       -> engine                     HDF5 run files, XDMF, PNG pictures and plots, provenance
#   analysis -> engine                     segregation index, profiles, observables, drift
#   engine                                 particles, contact law, walls, search, integration
# docs/architecture.md draws them.

function(dem_layer name)
  add_library(dem_${name} ${ARGN})
  target_include_directories(dem_${name} PUBLIC ${name}/include)
  target_link_libraries(dem_${name} PRIVATE tumbler_warnings)
endfunction()

dem_layer(engine
  engine/src/contact/law.cpp
  engine/src/particles.cpp
  engine/src/walls.cpp
  engine/src/cell_list.cpp
  engine/src/simulation.cpp
  engine/src/simulation_forces.cpp
  engine/src/simulation_order.cpp
  engine/src/step_schedule.cpp
  engine/src/checkpoint_file.cpp
)
target_link_libraries(dem_engine PUBLIC OpenMP::OpenMP_CXX)

dem_layer(io
  ${CMAKE_CURRENT_BINARY_DIR}/provenance.cpp
  io/src/run_file.cpp
  io/src/run_file_reader.cpp
  io/src/xdmf.cpp
  io/src/png_io.cpp
  io/src/pictures.cpp
  io/src/plots.cpp
  io/src/outputs.cpp
)
target_link_libraries(dem_io PUBLIC dem_engine h5 PRIVATE PNG::PNG ZLIB::ZLIB)  # zlib: the PNG chunk CRC

dem_layer(analysis
  analysis/src/analysis.cpp
  analysis/src/observables.cpp
  analysis/src/drift.cpp
  analysis/src/trajectories.cpp
  analysis/src/median_interval.cpp
)
target_link_libraries(dem_analysis PUBLIC dem_engine)

# The case-file parser on its own, so that the fuzz driver (tests/fuzz) can be built from the
# parsers alone, also with clang's libFuzzer; it needs only the engine's headers.
add_library(dem_case tumbler/src/case_reader.cpp tumbler/src/case_file.cpp)
target_include_directories(dem_case PUBLIC tumbler/include engine/include)
target_link_libraries(dem_case PRIVATE tumbler_warnings tomlplusplus::tomlplusplus)

dem_layer(tumbler
  tumbler/src/filling.cpp
  tumbler/src/rough_wall.cpp
  tumbler/src/scene.cpp
  tumbler/src/run.cpp
  tumbler/src/run_checkpoint.cpp
  tumbler/src/run_cost.cpp
  tumbler/src/run_results.cpp
  tumbler/src/combine.cpp
  tumbler/src/trajectory_output.cpp
)
target_link_libraries(dem_tumbler PUBLIC dem_case dem_io dem_analysis PRIVATE tomlplusplus::tomlplusplus)

dem_layer(peers
  peers/src/lammps_data.cpp
  peers/src/lammps_dump.cpp
  peers/src/shared_scene.cpp
  peers/src/compare_lammps.cpp
  peers/src/lammps_types.cpp
  peers/src/lammps_deck.cpp
  peers/src/frame_series.cpp
  peers/src/export_lammps.cpp
  peers/src/import_lammps.cpp
)
target_link_libraries(dem_peers PUBLIC dem_tumbler PRIVATE nlohmann_json::nlohmann_json)

# Everything above, for the tests.
add_library(dem INTERFACE)
target_link_libraries(dem INTERFACE dem_peers)

# Provenance (dem/io/provenance.hpp): regenerated on every build so the git revision is current.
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
          -P ${CMAKE_CURRENT_SOURCE_DIR}/io/cmake/provenance.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/provenance.cpp
  COMMENT "Recording build provenance" VERBATIM)
add_dependencies(dem_io dem_provenance)
