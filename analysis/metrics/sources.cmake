# analysis/metrics: statistics with consistency bounds (Eigen only).
target_sources(navmc_analysis PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/chi_square.cpp
  ${CMAKE_CURRENT_LIST_DIR}/consistency.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ensemble.cpp)
