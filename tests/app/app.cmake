navmc_test(test_config SOURCES app/test_config.cpp LIBS navmc::app)
# APP-TESTS
add_test(NAME bad_scenarios COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/app/bad_scenarios.sh $<TARGET_FILE:navmc> ${CMAKE_CURRENT_SOURCE_DIR}/app/bad)
set_tests_properties(bad_scenarios PROPERTIES TIMEOUT 600)
navmc_test(test_engine SOURCES app/test_engine.cpp LIBS navmc::runner)
navmc_test(test_sweep SOURCES app/test_sweep.cpp LIBS navmc::runner)
