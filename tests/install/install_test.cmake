# The installed-package test (ctest "install_package"): installs the current
# build into a fresh prefix with `cmake --install`, then configures, builds and
# runs tests/install/consumer, a project outside the tree that does
# find_package(navmc) and links navmc::nav and navmc::analysis.
#
# cmake -DNAVMC_BUILD_DIR=... -DNAVMC_SOURCE_DIR=... -DWORK_DIR=... -DCXX_COMPILER=...
#       [-DEigen3_DIR=...] [-DBUILD_TYPE=Release] [-DSANITIZE=ON] -P install_test.cmake
foreach(v NAVMC_BUILD_DIR NAVMC_SOURCE_DIR WORK_DIR CXX_COMPILER)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(step_output "${out}${err}" PARENT_SCOPE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_package: ${step} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "install_package: ${step}: ok")
endfunction()

# 1. Install.
run("cmake --install" ${CMAKE_COMMAND} --install ${NAVMC_BUILD_DIR} --prefix ${prefix} --config ${BUILD_TYPE})
file(GLOB_RECURSE config_file ${prefix}/*/navmcConfig.cmake)
file(GLOB_RECURSE version_file ${prefix}/*/navmcConfigVersion.cmake)
if(NOT config_file OR NOT version_file)
  message(FATAL_ERROR "install_package: navmcConfig.cmake / navmcConfigVersion.cmake not installed under ${prefix}")
endif()
foreach(h include/navmc/nav/core/earth.hpp include/navmc/nav/filter/ins_gnss_filter.hpp
          include/navmc/analysis/metrics/consistency.hpp include/navmc/analysis/metrics/chi_square.hpp
          include/navmc/analysis/metrics/ensemble.hpp)
  if(NOT EXISTS ${prefix}/${h})
    message(FATAL_ERROR "install_package: header ${h} not installed")
  endif()
endforeach()
# Only the public libraries: no app/sim/io code leaks into the package
# (navmc_nav_models is navmc::nav's model part, nav/CMakeLists.txt).
file(GLOB_RECURSE libs ${prefix}/*.a ${prefix}/*.so)
list(LENGTH libs n_libs)
if(NOT n_libs EQUAL 3)
  message(FATAL_ERROR "install_package: expected navmc_nav, navmc_nav_models and navmc_analysis only, installed: ${libs}")
endif()

# 2. Configure the outside project against the prefix only.
set(flags "")
if(SANITIZE)
  # The installed static libraries were compiled with the sanitizers: link their runtime.
  set(flags -DCMAKE_CXX_FLAGS=-fsanitize=address,undefined -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined)
endif()
set(eigen "")
if(Eigen3_DIR)
  set(eigen -DEigen3_DIR=${Eigen3_DIR})
endif()
run("configure consumer" ${CMAKE_COMMAND} -S ${NAVMC_SOURCE_DIR}/tests/install/consumer -B ${consumer_build}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix}
    ${eigen} ${flags})
string(REGEX MATCH "navmc::analysis include directories: [^\n]*" inc_line "${step_output}")
message(STATUS "install_package: ${inc_line}")
string(FIND "${inc_line}" "${prefix}/include/navmc" uses_prefix)
if(uses_prefix EQUAL -1)
  message(FATAL_ERROR "install_package: navmc::analysis does not use the installed headers: ${inc_line}")
endif()
# The prefix itself may lie inside the source tree (build/ in a clone, as in
# CI): take it out before looking for the source tree. Plain string search,
# not a regex: a path may hold regex characters.
string(REPLACE "${prefix}" "<prefix>" inc_outside "${inc_line}")
string(FIND "${inc_outside}" "${NAVMC_SOURCE_DIR}" in_source)
if(NOT in_source EQUAL -1)
  message(FATAL_ERROR "install_package: navmc::analysis points into the source tree: ${inc_line}")
endif()

# 3. Build and run it.
run("build consumer" ${CMAKE_COMMAND} --build ${consumer_build} --config ${BUILD_TYPE})
if(step_output MATCHES "warning:")
  message(FATAL_ERROR "install_package: the installed headers give warnings:\n${step_output}")
endif()
find_program(consumer_exe consumer PATHS ${consumer_build} ${consumer_build}/${BUILD_TYPE} NO_DEFAULT_PATH REQUIRED)
run("run consumer" ${consumer_exe})
message(STATUS "${step_output}")
if(NOT step_output MATCHES "consumer: OK")
  message(FATAL_ERROR "install_package: the consumer did not report OK")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
