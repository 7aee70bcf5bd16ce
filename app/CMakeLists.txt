add_executable(tumbler
  main.cpp
  cmd_collide.cpp
  cmd_geometry.cpp
  cmd_run.cpp
  cmd_combine.cpp
  cmd_verify.cpp
  cmd_predict.cpp
  cmd_bench.cpp
  cmd_compare_lammps.cpp
  cmd_pipeline.cpp
  cmd_verify_agreement.cpp
  cmd_export_lammps.cpp
  cmd_import_lammps.cpp
  cmd_sweep.cpp
  cmd_plot.cpp
  python_figures.cpp
)
target_link_libraries(tumbler PRIVATE pipeline sweep dem_peers bench_throughput reduced verify CLI11::CLI11 tumbler_warnings)
target_link_libraries(tumbler PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_definitions(tumbler PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# `cmake --install BUILD --prefix P`: the binary, and the documentation users read beside it.
install(TARGETS tumbler RUNTIME DESTINATION bin)
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_SOURCE_DIR}/CITATION.cff DESTINATION share/doc/tumbler)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION share/doc/tumbler/docs)
# The figure scripts `tumbler plot` runs (app/python_figures.hpp finds them here).
install(FILES ${CMAKE_SOURCE_DIR}/python/tumbler_plot.py ${CMAKE_SOURCE_DIR}/python/tumbler_io.py
        DESTINATION share/tumbler/python)
