# libFuzzer target for the scenario loader and unit parser (configure with
# -DNAVMC_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++; tools/fuzz.sh does it).
# Every navmc library is compiled with coverage instrumentation for the fuzzer
# (-fsanitize=fuzzer-no-link); add -DNAVMC_SANITIZE=ON for ASan + UBSan.
# yaml-cpp and HDF5 come from Debian uninstrumented and are linked normally.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NAVMC_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
target_compile_options(navmc_options INTERFACE -fsanitize=fuzzer-no-link)

# Only the loader: config/'s sources (NAVMC_CONFIG_SOURCES) and the engine's
# specs (engine/scenario.cpp) on top of sim/ and nav/'s models; no filter or
# trial instance (those are 20 units of fixed-size Eigen code, most of this
# build's time when they were in), so navmc_config itself is not linked.
add_executable(fuzz_scenario fuzz_scenario.cpp ${NAVMC_CONFIG_SOURCES} ${PROJECT_SOURCE_DIR}/engine/scenario.cpp)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_scenario PRIVATE navmc::sim navmc::analysis_io yaml-cpp navmc_options)
target_compile_definitions(fuzz_scenario PRIVATE NAVMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  NAVMC_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
