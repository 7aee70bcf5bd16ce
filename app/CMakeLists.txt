add_executable(tumbler
  main.cpp
  cmd_collide.cpp
  cmd_geometry.cpp
  cmd_run.cpp
  cmd_combine.cpp
  cmd_verify.cpp
  cmd_predict.cpp
  cmd_bench.cpp
)
target_link_libraries(tumbler PRIVATE dem reduced verify CLI11::CLI11 tumbler_warnings)
