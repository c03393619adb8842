# analysis/io: the only HDF5 code (RAII wrapper, atomic files, the run layout).
target_sources(navmc_io PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/h5.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/temp_file.cpp)
