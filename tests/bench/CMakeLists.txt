tumbler_gtest(bench_lammps_data_test SOURCES lammps_data_test.cpp LIBS dem LABEL fast TIMEOUT 60)
target_compile_definitions(bench_lammps_data_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tumbler_gtest(bench_lammps_dump_test SOURCES lammps_dump_test.cpp LIBS dem LABEL fast TIMEOUT 60)
tumbler_gtest(bench_observables_test SOURCES observables_test.cpp LIBS dem LABEL fast TIMEOUT 60)
# `tumbler compare-lammps` refuses bad options before any run, naming key, value and range.
tumbler_cli_test(compare_lammps_bad_blocks ARGS compare-lammps --lammps-dump none.dump --blocks 1 LABEL fast TIMEOUT 30)
set_tests_properties(compare_lammps_bad_blocks PROPERTIES PASS_REGULAR_EXPRESSION "--blocks = 1: must be in \\[2, 1000\\]")
tumbler_cli_test(compare_lammps_bad_every ARGS compare-lammps --lammps-dump none.dump --every 0.000003 LABEL fast TIMEOUT 30)
set_tests_properties(compare_lammps_bad_every PROPERTIES PASS_REGULAR_EXPRESSION "--every = 3e-06: must be a whole number of time steps")
tumbler_cli_test(compare_lammps_missing_dump ARGS compare-lammps --lammps-dump /nonexistent/physics.dump LABEL fast TIMEOUT 30)
set_tests_properties(compare_lammps_missing_dump PROPERTIES PASS_REGULAR_EXPRESSION "cannot open the dump '/nonexistent/physics.dump'")
tumbler_gtest(bench_bed_test SOURCES bench_bed_test.cpp LIBS dem bench_throughput LABEL fast TIMEOUT 120)
tumbler_gtest(bench_options_test SOURCES bench_options_test.cpp LIBS bench_throughput LABEL fast TIMEOUT 30)
# `tumbler bench` refuses bad options before building any scene (nothing is measured here).
foreach(bad "steps;-5;--steps = -5: must be in \\[1, 1000000000\\]"
            "steps;0;--steps = 0: must be in \\[1, 1000000000\\]"
            "threads;0;--threads = 0: must be in \\[1, 256\\]"
            "scene;paper-rough;--scene = 'paper-rough': must be one of scaled-smooth"
            "warmup;-3;--warmup = -3: must be >= 0"
            "dt-ratio;2;--dt-ratio = 2: must be 0 \\(the default\\) or in \\[5, 10000\\]")
  list(GET bad 0 option)
  list(GET bad 1 value)
  list(GET bad 2 message)
  tumbler_cli_test(bench_refuses_${option}_${value} ARGS bench --${option} ${value} LABEL fast TIMEOUT 30)
  set_tests_properties(bench_refuses_${option}_${value} PROPERTIES PASS_REGULAR_EXPRESSION "${message}")
endforeach()
