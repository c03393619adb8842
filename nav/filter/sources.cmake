# Sources of the navigation filter layer (error-state model, GNSS measurement
# models, Kalman filter); included from nav/CMakeLists.txt.
target_sources(navmc_nav PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/../ins/error_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../ins/error_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../gnss/loosely_coupled.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ins_gnss_filter.cpp)
