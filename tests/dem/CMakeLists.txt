tumbler_gtest(dem_contact_law_test SOURCES contact_law_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(dem_cell_list_test SOURCES cell_list_test.cpp LIBS dem LABEL fast TIMEOUT 120)
tumbler_gtest(dem_simulation_test SOURCES simulation_test.cpp LIBS dem LABEL fast TIMEOUT 120)

# The contact verification suite, and each injected fault: the suite must then fail.
tumbler_cli_test(verify_contact ARGS verify contact LABEL verify TIMEOUT 600)
foreach(fault gamma-sign mass-not-reduced history-not-rotated no-coulomb-cap wall-velocity-ignored)
  tumbler_cli_test(verify_contact_fault_${fault} ARGS verify contact --inject-fault ${fault}
    LABEL verify TIMEOUT 600 WILL_FAIL)
endforeach()
tumbler_cli_test(collide_json ARGS collide --d1-mm 2 --d2-mm 4 --e 0.87 --json LABEL fast TIMEOUT 60)
tumbler_gtest(dem_resort_test SOURCES resort_test.cpp LIBS dem LABEL fast TIMEOUT 120)
target_compile_definitions(dem_resort_test PRIVATE TUMBLER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
tumbler_gtest(dem_median_interval_test SOURCES median_interval_test.cpp LIBS dem LABEL fast TIMEOUT 120)
