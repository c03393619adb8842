find_package(GTest REQUIRED)
include(GoogleTest)

# navmc_test(NAME src... LIBS lib...) : one GoogleTest executable, discovered by ctest.
function(navmc_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main navmc_options)
  target_compile_definitions(${name} PRIVATE
    NAVMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NAVMC_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data/reference")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

navmc_test(test_nav_core SOURCES nav/test_rotation.cpp nav/test_earth.cpp nav/test_mechanization.cpp LIBS navmc::nav)
include(nav/filter.cmake OPTIONAL)
include(sim/trajectory.cmake OPTIONAL)
include(sim/sensors.cmake OPTIONAL)
include(analysis/analysis.cmake OPTIONAL)
include(app/app.cmake OPTIONAL)
include(reliability/reliability.cmake OPTIONAL)
