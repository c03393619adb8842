cmake_minimum_required(VERSION 3.25)
project(navmc VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NAVMC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(NAVMC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NAVMC_NATIVE "Tune for the build machine (-march=native); off by default so results do not depend on the CPU" OFF)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Per-target options; no global flags.
add_library(navmc_options INTERFACE)
target_compile_features(navmc_options INTERFACE cxx_std_20)
target_compile_options(navmc_options INTERFACE -Wall -Wextra -Wpedantic)
if(NAVMC_NATIVE)
  target_compile_options(navmc_options INTERFACE -march=native)
endif()
if(NAVMC_SANITIZE)
  target_compile_options(navmc_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(navmc_options INTERFACE -fsanitize=address,undefined)
endif()

configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/navmc/version.hpp @ONLY)

add_subdirectory(nav)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(app)

if(NAVMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
