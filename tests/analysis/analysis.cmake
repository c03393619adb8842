# tests/analysis: statistics, HDF5 layout, plotting script.
navmc_test(test_analysis
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/test_checks.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_chi_square.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_ensemble.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_epoch_statistics.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_h5.cpp
    ${CMAKE_CURRENT_LIST_DIR}/test_plot.cpp
  LIBS navmc::analysis navmc::io)
# The user-facing example links navmc::analysis alone: the consistency API needs
# nothing else from navmc.
navmc_test(test_consistency_example
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_consistency_example.cpp
  LIBS navmc::analysis)
