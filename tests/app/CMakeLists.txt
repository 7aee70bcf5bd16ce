# The agreement study's settings and DEM-result reading (pipeline/).
tumbler_gtest(app_agreement_test SOURCES agreement_test.cpp LIBS pipeline dem LABEL fast TIMEOUT 60)
target_compile_definitions(app_agreement_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The pipeline's quick mode on a tiny smooth scene (about 1 min on 2 cores), and the agreement
# study's quick mode on a smooth and a rough tiny scene (about 2.5 min): CI-tier soft contact.
tumbler_cli_test(pipeline_quick ARGS pipeline ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml
  --quick --force --quiet --out ${CMAKE_BINARY_DIR}/test-output/pipeline-quick LABEL verify TIMEOUT 300)
set_tests_properties(pipeline_quick PROPERTIES PASS_REGULAR_EXPRESSION "report: .*report.md")
tumbler_cli_test(verify_agreement_quick ARGS verify agreement --quick
  --cases ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-rough.toml
  --out ${CMAKE_BINARY_DIR}/test-output/agreement-quick LABEL verify TIMEOUT 600)
