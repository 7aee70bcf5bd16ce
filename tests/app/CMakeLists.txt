# The front end's agreement-study helpers (app/), compiled into the test directly.
tumbler_gtest(app_agreement_test SOURCES agreement_test.cpp ${CMAKE_SOURCE_DIR}/app/agreement_settings.cpp
  ${CMAKE_SOURCE_DIR}/app/dem_result.cpp LIBS dem tomlplusplus::tomlplusplus LABEL fast TIMEOUT 60)
target_include_directories(app_agreement_test PRIVATE ${CMAKE_SOURCE_DIR}/app)
target_compile_definitions(app_agreement_test PRIVATE TUMBLER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The pipeline's quick mode on a tiny smooth scene (about 1 min on 2 cores), and the agreement
# study's quick mode on a smooth and a rough tiny scene (about 2.5 min): CI-tier soft contact.
tumbler_cli_test(pipeline_quick ARGS pipeline ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml
  --quick --force --quiet --out ${CMAKE_BINARY_DIR}/test-output/pipeline-quick LABEL verify TIMEOUT 300)
set_tests_properties(pipeline_quick PROPERTIES PASS_REGULAR_EXPRESSION "report: .*report.md")
tumbler_cli_test(verify_agreement_quick ARGS verify agreement --quick
  --cases ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-smooth.toml ${CMAKE_SOURCE_DIR}/tests/scene/cases/pipeline-rough.toml
  --out ${CMAKE_BINARY_DIR}/test-output/agreement-quick LABEL verify TIMEOUT 600)
