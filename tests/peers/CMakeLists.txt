# The LAMMPS export and import (dem/peers: lammps_types, lammps_deck, import_lammps, frame_series).
tumbler_gtest(peers_lammps_types_test SOURCES lammps_types_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(peers_import_lammps_test SOURCES import_lammps_test.cpp LIBS dem LABEL verify TIMEOUT 300)
target_compile_definitions(peers_import_lammps_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The exported deck in the real LAMMPS, 1 and 2 MPI ranks (45 s on 2 cores). Label `peers`:
# skipped (exit 77) with a message where `lmp` is not installed, as in CI (no peers there);
# `ctest -L peers` runs it alone.
add_test(NAME peers_lammps_deck
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lammps_deck_test.sh $<TARGET_FILE:tumbler> ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/test-output/peers-lammps)
set_tests_properties(peers_lammps_deck PROPERTIES LABELS peers TIMEOUT 900 SKIP_RETURN_CODE 77)
