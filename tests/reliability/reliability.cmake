# tests/reliability: navmc as a process under interrupts, write failures and
# divergence; the fuzz target's regressions replayed in every build.
navmc_test(test_reliability SOURCES reliability/test_reliability.cpp LIBS navmc::io)
target_compile_definitions(test_reliability PRIVATE NAVMC_BINARY="$<TARGET_FILE:navmc>")
add_dependencies(test_reliability navmc)

# The fuzz target without libFuzzer: replays every regression, the seeds, the
# malformed scenarios and the shipped scenarios (ASan + UBSan in the sanitizer build).
add_executable(fuzz_replay fuzz/fuzz_scenario.cpp fuzz/replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE navmc::runner navmc_options)
target_compile_definitions(fuzz_replay PRIVATE NAVMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME fuzz_replay COMMAND fuzz_replay
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds
  ${CMAKE_CURRENT_SOURCE_DIR}/app/bad ${CMAKE_CURRENT_SOURCE_DIR}/reliability ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(fuzz_replay PROPERTIES TIMEOUT 300)
# The same regressions through the command line: `navmc check` exits 0 or 2, never crashes.
add_test(NAME fuzz_regressions_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_regressions.sh
  $<TARGET_FILE:navmc> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set_tests_properties(fuzz_regressions_check PROPERTIES TIMEOUT 300)
