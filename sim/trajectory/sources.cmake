# sim/trajectory: the truth generator (segments, waypoints, Groves CSV profiles).
target_sources(navmc_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/truth.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kinematics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/segments.cpp
  ${CMAKE_CURRENT_LIST_DIR}/waypoints.cpp
  ${CMAKE_CURRENT_LIST_DIR}/profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/generate.cpp
)
