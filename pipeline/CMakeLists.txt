# The coupling of the two models (docs/agreement.md): a DEM run, its drift windows, the reduced
# model's blind predictions from them, the report, and the agreement study. The front end (app/)
# only parses options and prints.
add_library(pipeline
  src/agreement_settings.cpp
  src/dem_result.cpp
  src/window_prediction.cpp
  src/pipeline.cpp
  src/pipeline_report.cpp
  src/agreement.cpp
  src/run_inputs.cpp
)
target_include_directories(pipeline PUBLIC include)
target_link_libraries(pipeline PUBLIC dem_tumbler reduced verify PRIVATE tomlplusplus::tomlplusplus tumbler_warnings)
target_compile_definitions(pipeline PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
