navmc_test(test_config SOURCES app/test_config.cpp LIBS navmc::app)
# APP-TESTS
add_test(NAME bad_scenarios COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_scenarios.sh $<TARGET_FILE:navmc> ${CMAKE_CURRENT_SOURCE_DIR}/app/bad)
set_tests_properties(bad_scenarios PROPERTIES TIMEOUT 600)
navmc_test(test_engine SOURCES app/test_engine.cpp LIBS navmc::runner)
navmc_test(test_sweep SOURCES app/test_sweep.cpp LIBS navmc::runner)
# The MPI build's record codec and scenario round trip (app/mpi/), in every build.
navmc_test(test_mpi_codec SOURCES app/test_mpi_codec.cpp ${PROJECT_SOURCE_DIR}/app/mpi/record_codec.cpp
  LIBS navmc::runner)
# Consistency gate (analysis/metrics/checks.cpp, app/config/checks_config.cpp,
# app/check_report.cpp): parsing and evaluation, then the real binary.
navmc_test(test_checks SOURCES app/test_checks.cpp LIBS navmc::runner)
add_test(NAME check_gate COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/check_gate.sh $<TARGET_FILE:navmc>
  ${CMAKE_CURRENT_SOURCE_DIR}/app/checks)
set_tests_properties(check_gate PROPERTIES TIMEOUT 300)
# The installed package: cmake --install into a temporary prefix, then a project
# outside the tree (tests/install/consumer) does find_package(navmc).
add_test(NAME install_package COMMAND ${CMAKE_COMMAND}
  -DNAVMC_BUILD_DIR=${PROJECT_BINARY_DIR} -DNAVMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_package -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DEigen3_DIR=${Eigen3_DIR} -DBUILD_TYPE=$<CONFIG> -DSANITIZE=${NAVMC_SANITIZE}
  -P ${PROJECT_SOURCE_DIR}/tests/install/install_test.cmake)
set_tests_properties(install_package PROPERTIES TIMEOUT 300)
navmc_test(test_effective SOURCES app/test_effective.cpp LIBS navmc::runner)
