# I/O: case files, run files (HDF5 + XDMF), pictures, the geometry reference command.
tumbler_gtest(io_case_file_test SOURCES case_file_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(io_case_roundtrip_test SOURCES case_roundtrip_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(io_run_file_test SOURCES run_file_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(io_pictures_test SOURCES pictures_test.cpp LIBS dem LABEL fast TIMEOUT 120)
