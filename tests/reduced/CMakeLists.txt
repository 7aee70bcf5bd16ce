# Reduced model: unit and property tests (fast), verification cases and their fault twins (verify).
tumbler_gtest(reduced_geometry_test SOURCES geometry_test.cpp LIBS reduced LABEL fast TIMEOUT 120)
tumbler_gtest(reduced_drift_table_test SOURCES drift_table_test.cpp LIBS reduced h5 LABEL fast TIMEOUT 120)
tumbler_gtest(reduced_scheme_test SOURCES scheme_test.cpp LIBS reduced LABEL fast TIMEOUT 120)
tumbler_gtest(reduced_steady_state_test SOURCES steady_state_test.cpp LIBS reduced LABEL fast TIMEOUT 120)
tumbler_gtest(reduced_transient_property_test SOURCES transient_property_test.cpp LIBS reduced
  LABEL fast TIMEOUT 300)
tumbler_gtest(reduced_closure_pattern_test SOURCES closure_pattern_test.cpp LIBS reduced LABEL fast TIMEOUT 120)
tumbler_gtest(reduced_state_drift_test SOURCES state_drift_test.cpp LIBS reduced LABEL fast TIMEOUT 120)
target_compile_definitions(reduced_state_drift_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
tumbler_gtest(reduced_uncertainty_test SOURCES uncertainty_test.cpp LIBS reduced LABEL fast TIMEOUT 120)

if(TARGET tumbler)
  # Every verification case on its own, and each case under each injected fault: it must fail.
  foreach(case conservation steady-order manufactured symmetry hard-cases segregation)
    tumbler_cli_test(reduced_verify_${case} ARGS verify reduced --case ${case} LABEL verify TIMEOUT 300)
    foreach(fault flux-sign area-ignored jacobian-perturbed diffusion-halved)
      tumbler_cli_test(reduced_verify_${case}_fault_${fault}
        ARGS verify reduced --case ${case} --inject-fault ${fault} LABEL verify TIMEOUT 300 WILL_FAIL)
    endforeach()
  endforeach()
  tumbler_cli_test(reduced_verify_json ARGS verify reduced --case symmetry --json LABEL verify TIMEOUT 120)

  # The front end: closure and drift-table predictions, and bad input that must be refused.
  tumbler_cli_test(reduced_predict_closure_json ARGS predict --fill 0.3 --json LABEL fast TIMEOUT 60)
  # The closure sampled into a CSV table must give the closure's own pattern and index.
  add_test(NAME reduced_predict_csv COMMAND tumbler predict
    --drift ${PROJECT_SOURCE_DIR}/cases/reduced/closure_f30.csv --radius 0.07 --fill 0.3 --json)
  set_tests_properties(reduced_predict_csv PROPERTIES LABELS fast TIMEOUT 60
    PASS_REGULAR_EXPRESSION "\"pattern\": \"SLS\",[^}]*\"I_inf\": -0\\.3581")
  # Bad input must be refused with a message naming the key, the value and the range.
  function(reduced_refuses name regex)
    add_test(NAME ${name} COMMAND tumbler ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS fast TIMEOUT 60 PASS_REGULAR_EXPRESSION "${regex}")
  endfunction()
  reduced_refuses(reduced_predict_bad_fill "fill = 1.3 is out of range: must lie in the open interval \\(0, 1\\)"
    predict --fill 1.3)
  reduced_refuses(reduced_predict_bad_fraction "large-fraction = 0 is out of range"
    predict --large-fraction 0)
  reduced_refuses(reduced_predict_bad_table "column var_dx_small_m2 row 2 = -9e-06 is out of range: must be finite and >= 0"
    predict --drift ${PROJECT_SOURCE_DIR}/cases/reduced/bad_negative_variance.csv)
  reduced_refuses(reduced_predict_table_in_mm "x_m row 2 = 20 m is out of range"
    predict --drift ${PROJECT_SOURCE_DIR}/cases/reduced/bad_millimetres.csv)
  # strtod would read 0x1p-17 (hexadecimal) as 7.6e-06: refused, naming line, column and row.
  reduced_refuses(reduced_predict_table_hexadecimal
    "bad_hexadecimal.csv:3: column var_dx_small_m2 row 2 = '0x1p-17' is not a plain decimal number"
    predict --drift ${PROJECT_SOURCE_DIR}/cases/reduced/bad_hexadecimal.csv)
  # A mean drift of 0.2 m per pass in a tumbler 0.14 m across.
  reduced_refuses(reduced_predict_drift_beyond_diameter
    "column mean_dx_small_m row 3 = 0.2 m is out of range: .mean_dx_small_m. must be <= the diameter 2R = 0.14 m"
    predict --drift ${PROJECT_SOURCE_DIR}/cases/reduced/bad_drift_beyond_diameter.csv --radius 0.07)
  reduced_refuses(reduced_verify_unknown_fault "inject-fault = 'no-such-fault' is unknown"
    verify reduced --inject-fault no-such-fault)
endif()

tumbler_gtest(reduced_output_test SOURCES output_test.cpp LIBS reduced h5 LABEL fast TIMEOUT 120)

if(TARGET tumbler)
  # The HDF5 form of the same table (group /drift) must give the same prediction as the CSV one.
  add_test(NAME reduced_predict_hdf5 COMMAND tumbler predict
    --drift ${PROJECT_SOURCE_DIR}/cases/reduced/closure_f30.h5 --fill 0.3 --json)
  set_tests_properties(reduced_predict_hdf5 PROPERTIES LABELS fast TIMEOUT 60
    PASS_REGULAR_EXPRESSION "\"pattern\": \"SLS\"")
endif()

if(TARGET tumbler)
  # Drift by state: the R = 7 cm rough 2 mm 30 % ring-wall run's table at t = 13.65 s (its
  # <run>_drift_state.csv). The model names the nodes it kept; --pool-states is the x-only model
  # of the same passes; resampling is for x-only tables and is refused here.
  set(state_table ${PROJECT_SOURCE_DIR}/cases/reduced/paper_rings_state_t13.csv)
  add_test(NAME reduced_predict_by_state COMMAND tumbler predict --drift ${state_table} --radius 0.07 --fill 0.3 --json)
  set_tests_properties(reduced_predict_by_state PROPERTIES LABELS fast TIMEOUT 60
    PASS_REGULAR_EXPRESSION "\"drift_model\": \"by state, nodes c_large = 0.1 \\(0 rows\\) 0.3 \\(2 rows\\) 0.5 \\(18 rows\\) 0.7 \\(4 rows\\); kept 3")
  add_test(NAME reduced_predict_by_state_pooled COMMAND tumbler predict --drift ${state_table} --radius 0.07 --fill 0.3 --pool-states --json)
  set_tests_properties(reduced_predict_by_state_pooled PROPERTIES LABELS fast TIMEOUT 60
    PASS_REGULAR_EXPRESSION "\"drift_model\": \"x only \\(the table by state's bins pooled\\)\"")
  reduced_refuses(reduced_predict_by_state_no_uncertainty "--uncertainty = 8 is not available with drift by state"
    predict --drift ${state_table} --radius 0.07 --fill 0.3 --uncertainty 8)
  reduced_refuses(reduced_predict_by_state_min_passes "no composition bin has a row with state-min-passes = 1000000 passes"
    predict --drift ${state_table} --radius 0.07 --fill 0.3 --state-min-passes 1e6)
  # Options of drift by state on an x-only table, and a table by state that does not fit the bed.
  reduced_refuses(reduced_predict_pool_states_needs_states "--pool-states needs a table by state"
    predict --drift ${PROJECT_SOURCE_DIR}/cases/reduced/closure_f30.csv --fill 0.3 --pool-states)
  reduced_refuses(reduced_predict_min_passes_needs_states "--state-min-passes = 50 applies to drift by state only"
    predict --drift ${PROJECT_SOURCE_DIR}/cases/reduced/closure_f30.csv --fill 0.3 --state-min-passes 50)
  reduced_refuses(reduced_predict_by_state_beyond_the_radius "c_large = 0.1\\):2: column x_m row 1 = -0.0595 m is out of range: .x_m. must be <= the radius = 0.035 m"
    predict --drift ${state_table} --radius 0.035 --fill 0.3)
endif()
