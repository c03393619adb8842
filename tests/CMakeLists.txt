# The GoogleTest suites, one per room, mirroring the tree, plus the tests of
# the real binary (scripts). Every source is listed: a missing file is a
# configure error, never a silently dropped test.
find_package(GTest REQUIRED)
include(GoogleTest)

# navmc_test(NAME SOURCES src... LIBS lib...) : one GoogleTest executable, discovered by ctest.
# COST: ctest's scheduling weight of every test of the executable (ctest -j
# starts the costliest first; a fresh clone has no timing history, and a long
# test started last would run alone at the end).
function(navmc_test name)
  cmake_parse_arguments(T "" "COST" "SOURCES;LIBS" ${ARGN})
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main navmc_options)
  # The test sources at -O1 in Release: what they test (the libraries, the
  # filter and trial instances) keeps the build's -O3; the suites' own code
  # is checks, and at -O1 they compile 18% faster (measured 2026-12-22, the
  # 2-core VM: 378 s -> 309 s of compile time for the test objects).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  # GCC 12 reports -Warray-bounds and -Wstringop-overflow inside libstdc++'s
  # std::string (char_traits.h, its known false positives) when the standard
  # headers come from the precompiled header, which loses their system-header
  # status; without it the same units compile silently.
  if(NAVMC_PCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${name} PRIVATE -Wno-array-bounds -Wno-stringop-overflow)
  endif()
  target_compile_definitions(${name} PRIVATE
    NAVMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    NAVMC_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data/reference")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 COST ${T_COST})
endfunction()

# ---- nav/: the estimator
navmc_test(test_nav_core SOURCES nav/test_rotation.cpp nav/test_earth.cpp nav/test_mechanization.cpp LIBS navmc::nav)
# The navigation filter layer (nav/ins error model, nav/gnss, nav/filter).
navmc_test(test_nav_filter
  SOURCES nav/test_error_model.cpp nav/test_kalman.cpp nav/test_filter.cpp nav/test_fast_paths.cpp
          nav/test_layout_fit.cpp support/eigenvalues.cpp
  LIBS navmc::nav)

# ---- sim/: truth and sensors
# Random streams, IMU error model, GNSS receiver, Allan variance.
navmc_test(test_sensors
  SOURCES sim/test_random.cpp sim/test_imu.cpp sim/test_gnss.cpp sim/test_allan.cpp
  LIBS navmc::sim navmc::analysis OpenMP::OpenMP_CXX)
# GNSS satellites (issue 19): constellation, visibility, DOP; ranging errors and the least-squares fix.
navmc_test(test_gnss_sky SOURCES sim/test_constellation.cpp nav/test_gnss_geometry.cpp LIBS navmc::sim)
navmc_test(test_vehicle SOURCES sim/test_vehicle.cpp nav/test_stationarity.cpp LIBS navmc::sim)
navmc_test(test_gnss_ranging SOURCES sim/test_ranging_errors.cpp nav/test_least_squares.cpp LIBS navmc::sim)
# Truth generator: physics tests.
navmc_test(test_trajectory SOURCES sim/test_trajectory.cpp sim/test_trajectory_roundtrip.cpp sim/test_trajectory_profile.cpp
  LIBS navmc::sim)

# ---- analysis/: statistics, HDF5 layout, plotting script
# test_h5 reads files with the HDF5 C API as an independent check of the wrapper.
navmc_test(test_analysis
  SOURCES analysis/test_chi_square.cpp analysis/test_epoch_statistics.cpp analysis/test_ensemble.cpp
          analysis/test_checks.cpp analysis/test_h5.cpp analysis/test_plot.cpp
  LIBS navmc::analysis navmc::analysis_io hdf5::hdf5)
# The user-facing example links navmc::analysis alone: the consistency API needs
# nothing else from navmc.
# Allan-deviation fit of a static log (issue 21), with the log reader and the YAML it writes.
navmc_test(test_allan_fit SOURCES analysis/test_allan_fit.cpp LIBS navmc::cli)
navmc_test(test_consistency_example SOURCES analysis/test_consistency_example.cpp LIBS navmc::analysis)

# ---- engine/: beliefs, trials, the ensemble against theory
# The beliefs need a loaded scenario only; the ensemble tests run the command line's run (cmd_run, run_monte_carlo).
navmc_test(test_beliefs SOURCES engine/test_beliefs.cpp LIBS navmc::config navmc::engine)
navmc_test(test_engine SOURCES engine/test_engine.cpp engine/test_satellites.cpp engine/test_land_vehicle.cpp
  LIBS navmc::cli COST 20)
# The covariance analysis against a matched filter, closed forms and Monte Carlo.
navmc_test(test_covariance SOURCES engine/test_covariance.cpp LIBS navmc::config navmc::engine COST 100)

# ---- mpi/: the record codec and scenario round trip of the MPI build, in every build
navmc_test(test_record_codec SOURCES mpi/test_record_codec.cpp LIBS navmc::config navmc::engine navmc_record_codec)

# ---- app/: the configuration language and the command line
navmc_test(test_config SOURCES app/test_config.cpp LIBS navmc::config)
# The scenario's imu: and gnss: blocks and the preset files; its `trajectory:` block.
navmc_test(test_sensors_config SOURCES app/test_sensors_config.cpp LIBS navmc::config)
navmc_test(test_trajectory_config SOURCES app/test_trajectory_config.cpp LIBS navmc::config)
navmc_test(test_sweep SOURCES app/test_sweep.cpp LIBS navmc::cli)
# Interop: export then replay, the KF-GINS formats, bad input (issue 21).
navmc_test(test_interop SOURCES app/test_interop.cpp LIBS navmc::config)
navmc_test(test_effective SOURCES app/test_effective.cpp LIBS navmc::config)
navmc_test(test_lint SOURCES app/test_lint.cpp LIBS navmc::config)
# Consistency gate: parsing and evaluation, then the real binary.
navmc_test(test_checks SOURCES app/test_checks.cpp LIBS navmc::cli)
add_test(NAME check_gate COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/check_gate.sh $<TARGET_FILE:navmc>
  ${CMAKE_CURRENT_SOURCE_DIR}/app/checks)
set_tests_properties(check_gate PROPERTIES TIMEOUT 300)
# Gauss-Markov and consider states against the gate (issue 17).
add_test(NAME honest_models COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/honest_models.sh $<TARGET_FILE:navmc>
  ${CMAKE_CURRENT_SOURCE_DIR}/app/honest)
set_tests_properties(honest_models PROPERTIES TIMEOUT 900 COST 1000)
# Shipped scenarios that pass their own gate keep passing it (issue 31).
add_test(NAME shipped_gates COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/shipped_gates.sh $<TARGET_FILE:navmc>
  ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(shipped_gates PROPERTIES TIMEOUT 900 COST 1000)
# navmc budget and the covariance sweep from the command line (issue 18).
add_test(NAME budget_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/budget_cli.sh $<TARGET_FILE:navmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(budget_cli PROPERTIES TIMEOUT 300)
# navmc export and replay from the command line (issue 21).
add_test(NAME interop_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/interop_cli.sh $<TARGET_FILE:navmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(interop_cli PROPERTIES TIMEOUT 300)
# GNSS satellites from the command line: urban canyon, plots, the coupling trade study (issue 19).
add_test(NAME satellites_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/satellites_cli.sh $<TARGET_FILE:navmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(satellites_cli PROPERTIES TIMEOUT 300)
add_test(NAME vehicle_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/vehicle_cli.sh $<TARGET_FILE:navmc> ${PROJECT_SOURCE_DIR})
set_tests_properties(vehicle_cli PROPERTIES TIMEOUT 300)
add_test(NAME bad_scenarios COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_scenarios.sh $<TARGET_FILE:navmc>
  ${CMAKE_CURRENT_SOURCE_DIR}/app/bad)
set_tests_properties(bad_scenarios PROPERTIES TIMEOUT 600)
# Scheduling weights of the longer scripts (seconds of a Release run, 2026-12-22).
set_tests_properties(check_gate budget_cli interop_cli satellites_cli vehicle_cli bad_scenarios PROPERTIES COST 10)
# The installed package: cmake --install into a temporary prefix, then a project
# outside the tree (tests/install/consumer) does find_package(navmc).
add_test(NAME install_package COMMAND ${CMAKE_COMMAND}
  -DNAVMC_BUILD_DIR=${PROJECT_BINARY_DIR} -DNAVMC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_package -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DEigen3_DIR=${Eigen3_DIR} -DBUILD_TYPE=$<CONFIG> -DSANITIZE=${NAVMC_SANITIZE}
  -P ${PROJECT_SOURCE_DIR}/tests/install/install_test.cmake)
set_tests_properties(install_package PROPERTIES TIMEOUT 300 COST 10)

# ---- reliability: navmc as a process under interrupts, write failures and
# divergence; the fuzz target's regressions replayed in every build.
navmc_test(test_reliability SOURCES reliability/test_reliability.cpp LIBS navmc::analysis_io hdf5::hdf5)
target_compile_definitions(test_reliability PRIVATE NAVMC_BINARY="$<TARGET_FILE:navmc>")
add_dependencies(test_reliability navmc)
# The fuzz target without libFuzzer: replays every regression, the seeds, the
# malformed scenarios and the shipped scenarios (ASan + UBSan in the sanitizer build).
add_executable(fuzz_replay fuzz/fuzz_scenario.cpp fuzz/replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE navmc::config navmc_options)
target_compile_definitions(fuzz_replay PRIVATE NAVMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME fuzz_replay COMMAND fuzz_replay
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds
  ${CMAKE_CURRENT_SOURCE_DIR}/app/bad ${CMAKE_CURRENT_SOURCE_DIR}/reliability ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(fuzz_replay PROPERTIES TIMEOUT 300)
# The same regressions through the command line: `navmc check` exits 0 or 2, never crashes.
add_test(NAME fuzz_regressions_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_regressions.sh
  $<TARGET_FILE:navmc> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set_tests_properties(fuzz_regressions_check PROPERTIES TIMEOUT 300)

# ---- docs: every relative link in README.md and docs/*.md resolves (files and
# #anchors), and every EQUATIONS.md "Section" citation in the sources names a
# heading of docs/EQUATIONS.md; the second test runs the same check on a fixture
# of broken links and must find exactly the ones listed in its expected.txt.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME docs_links
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME docs_links_detects_broken
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py
          --root ${CMAKE_CURRENT_SOURCE_DIR}/docs/fixtures/broken --expect-fail)
set_tests_properties(docs_links docs_links_detects_broken PROPERTIES TIMEOUT 60)

# Precompiled headers (cmake/Precompiled.cmake): the GoogleTest suites share one.
navmc_precompile(${CMAKE_CURRENT_SOURCE_DIR})
