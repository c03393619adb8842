# analysis/metrics: statistics with consistency bounds (Eigen only).
target_sources(navmc_analysis PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/checks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chi_square.cpp
  ${CMAKE_CURRENT_LIST_DIR}/consistency.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ensemble.cpp
  ${CMAKE_CURRENT_LIST_DIR}/epoch_statistics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/format.cpp)
