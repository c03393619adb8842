cmake_minimum_required(VERSION 3.25)
project(navmc VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NAVMC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(NAVMC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NAVMC_MPI "Build navmc with MPI: mpirun -np K navmc run|sweep spreads the trials over K ranks (mpi/)" OFF)
option(NAVMC_NATIVE "Tune for the build machine (-march=native); off by default so results do not depend on the CPU" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
if(NAVMC_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the deprecated C++ bindings
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Per-target options; no global flags.
add_library(navmc_options INTERFACE)
target_compile_features(navmc_options INTERFACE cxx_std_20)
target_compile_options(navmc_options INTERFACE -Wall -Wextra -Wpedantic)
if(NAVMC_NATIVE)
  target_compile_options(navmc_options INTERFACE -march=native)
endif()
# GCC's garbage collector collects later (a larger heap before the first
# collection and between them): the objects are byte-identical, each unit
# compiles 6-12% faster for 10-17% more compiler memory (1.25 GB at most per
# job). Measured 2026-12-22, GCC 12, docs/PERFORMANCE.md "Build time".
target_compile_options(navmc_options INTERFACE
  "$<$<CXX_COMPILER_ID:GNU>:--param=ggc-min-expand=100;--param=ggc-min-heapsize=1048576>")
# Eigen's own OpenMP threads off: navmc parallelizes over trials and sweep
# points. Eigen otherwise splits each large dynamic product of the covariance
# analysis over the OpenMP threads, and on 2 cores the budget of
# trade-elevation-mask (147 x 147 per source) spent 57% of its time in
# libgomp waiting (perf, 2026-12-22).
target_compile_definitions(navmc_options INTERFACE EIGEN_DONT_PARALLELIZE)
if(NAVMC_SANITIZE)
  target_compile_options(navmc_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(navmc_options INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's manual: sanitizers raise the rate of false -Wmaybe-uninitialized
    # warnings (here: inside std::regex's std::function moves). The Release
    # build keeps the warning, so real cases are still reported there.
    target_compile_options(navmc_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()

include(cmake/Precompiled.cmake)  # NAVMC_PCH, navmc_precompile()
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/navmc/version.hpp @ONLY)

include(GNUInstallDirs)  # install destinations, used by nav/ and analysis/
include(cmake/StateSizes.cmake)  # NAVMC_STATE_CAPACITIES, one instantiation unit per capacity (nav/, engine/)
# The rooms, in the order of their arrows (docs/ARCHITECTURE.md).
add_subdirectory(nav)
add_subdirectory(analysis)
add_subdirectory(sim)
add_subdirectory(engine)
add_subdirectory(config)
add_subdirectory(study)
add_subdirectory(mpi)
add_subdirectory(app)

# Package: `cmake --install` gives lib/, include/navmc/ and lib/cmake/navmc/ with
# navmcConfig.cmake, so a user's project does find_package(navmc) and links
# navmc::nav and navmc::analysis (tests/install/ builds such a project).
include(CMakePackageConfigHelpers)
set(NAVMC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/navmc)
install(EXPORT navmcTargets NAMESPACE navmc:: DESTINATION ${NAVMC_CMAKE_DIR})
configure_package_config_file(cmake/navmcConfig.cmake.in ${PROJECT_BINARY_DIR}/navmcConfig.cmake
  INSTALL_DESTINATION ${NAVMC_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/navmcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/navmcConfig.cmake ${PROJECT_BINARY_DIR}/navmcConfigVersion.cmake
  DESTINATION ${NAVMC_CMAKE_DIR})

if(NAVMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
option(NAVMC_FUZZ "Build the libFuzzer target for the scenario loader (clang++ only; tools/fuzz.sh)" OFF)
# MPI tests (tests/mpi/): registered whenever NAVMC_MPI is on, also with
# NAVMC_BUILD_TESTS=OFF, so that tools/test.sh can build just navmc with MPI.
if(NAVMC_MPI)
  enable_testing()
  add_subdirectory(tests/mpi)
endif()
if(NAVMC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Precompiled headers for every target (tests/CMakeLists.txt does its own,
# where GoogleTest is found).
navmc_precompile(nav analysis sim engine config study mpi app)
