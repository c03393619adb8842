# Tests of the navigation filter layer (nav/ins error model, nav/gnss, nav/filter);
# included from tests/CMakeLists.txt.
navmc_test(test_nav_filter
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_error_model.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_kalman.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_filter.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_fast_paths.cpp
  LIBS navmc::nav)
