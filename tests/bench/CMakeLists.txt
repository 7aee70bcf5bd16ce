tumbler_gtest(bench_lammps_data_test SOURCES lammps_data_test.cpp LIBS dem LABEL fast TIMEOUT 60)
target_compile_definitions(bench_lammps_data_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tumbler_gtest(bench_lammps_dump_test SOURCES lammps_dump_test.cpp LIBS dem LABEL fast TIMEOUT 60)
tumbler_gtest(bench_observables_test SOURCES observables_test.cpp LIBS dem LABEL fast TIMEOUT 60)
