# Precompiled headers (NAVMC_PCH, on by default). Every navmc unit includes
# Eigen and the standard library, every test GoogleTest as well; parsed once
# per build instead of once per unit (docs/BUILDING.md has what it saves).
# GCC uses a precompiled header only with the flags and predefined macros it
# was made with, so there is one per set of them: with or without GoogleTest
# (the tests, at -O1) and with or without OpenMP (_OPENMP); every compiled
# target reuses the one that matches it. tools/fuzz.sh builds with
# NAVMC_PCH=OFF and tests/install builds a project against the installed
# headers without them, so a missing #include still fails a build.
option(NAVMC_PCH "Precompile the common headers (Eigen, the standard library; GoogleTest for the tests)" ON)

set(NAVMC_PCH_HEADERS
  <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstdio> <cstdlib> <filesystem> <functional>
  <limits> <map> <memory> <optional> <sstream> <stdexcept> <string> <string_view> <vector>
  <Eigen/Core> <Eigen/Cholesky> <Eigen/Geometry> <Eigen/LU>)

# navmc_links(<out> <target> <library>): TRUE in <out> when <target> links
# <library>, directly or through the libraries it links.
function(navmc_links out target library)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(NOT TARGET ${t} OR t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(alias ${t} ALIASED_TARGET)
    if(alias)
      list(APPEND todo ${alias})
      continue()
    endif()
    if(t STREQUAL library)
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
    get_target_property(type ${t} TYPE)
    set(deps "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    foreach(d IN LISTS deps)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
      list(APPEND todo ${d})
    endforeach()
  endwhile()
  set(${out} FALSE PARENT_SCOPE)
endfunction()

# navmc_pch_target(<name> <gtest> <openmp>): the target that makes one precompiled header.
function(navmc_pch_target name gtest openmp)
  if(TARGET ${name})
    return()
  endif()
  set(unit "${PROJECT_BINARY_DIR}/generated/pch.cpp")
  file(CONFIGURE OUTPUT "${unit}" CONTENT "// The unit that makes navmc's precompiled headers (cmake/Precompiled.cmake).\n")
  add_library(${name} OBJECT "${unit}")
  target_link_libraries(${name} PRIVATE navmc_options Eigen3::Eigen)
  set(headers ${NAVMC_PCH_HEADERS})
  if(gtest)
    target_link_libraries(${name} PRIVATE GTest::gtest)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)  # as navmc_test() (tests/CMakeLists.txt)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  if(openmp)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  target_precompile_headers(${name} PRIVATE ${headers})
endfunction()

# navmc_precompile(<dir>...): every compiled target defined in <dir> (not
# recursively) reuses the precompiled header of its flags.
function(navmc_precompile)
  if(NOT NAVMC_PCH)
    return()
  endif()
  foreach(dir IN LISTS ARGN)
    get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t IN LISTS targets)
      get_target_property(type ${t} TYPE)
      if(NOT type MATCHES "^(STATIC_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$" OR t MATCHES "^navmc_pch")
        continue()
      endif()
      navmc_links(gtest ${t} GTest::gtest)
      navmc_links(openmp ${t} OpenMP::OpenMP_CXX)
      set(name navmc_pch)
      if(gtest)
        string(APPEND name _gtest)
      endif()
      if(openmp)
        string(APPEND name _openmp)
      endif()
      navmc_pch_target(${name} ${gtest} ${openmp})
      target_precompile_headers(${t} REUSE_FROM ${name})
    endforeach()
  endforeach()
endfunction()
