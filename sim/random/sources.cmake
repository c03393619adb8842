# sim/random: counter-based random streams (Philox4x32-10) and the ziggurat normal sampler.
target_sources(navmc_sim PRIVATE ${CMAKE_CURRENT_LIST_DIR}/rng.cpp)
