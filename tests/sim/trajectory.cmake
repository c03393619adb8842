# Truth generator: physics tests (sim) and the scenario parser of `trajectory:` (app).
navmc_test(test_trajectory SOURCES sim/test_trajectory.cpp sim/test_trajectory_roundtrip.cpp sim/test_trajectory_profile.cpp LIBS navmc::sim)
navmc_test(test_trajectory_config SOURCES app/test_trajectory_config.cpp LIBS navmc::app)
