# analysis/allan: overlapping Allan deviation and theoretical curves (Eigen only).
target_sources(navmc_analysis PRIVATE ${CMAKE_CURRENT_LIST_DIR}/allan.cpp)
