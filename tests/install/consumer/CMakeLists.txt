# A user's project, outside the navmc tree: it sees navmc only through the
# installed package (find_package with CMAKE_PREFIX_PATH set to the prefix).
cmake_minimum_required(VERSION 3.25)
project(navmc_consumer LANGUAGES CXX)

find_package(navmc 0.1 REQUIRED COMPONENTS nav analysis)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE navmc::analysis navmc::nav)
# The installed headers compile cleanly with the warnings navmc itself uses.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic)
endif()

# The headers must come from the install prefix, not the source tree.
get_target_property(inc navmc::analysis INTERFACE_INCLUDE_DIRECTORIES)
message(STATUS "navmc::analysis include directories: ${inc}")
message(STATUS "navmc found in: ${navmc_DIR} (version ${navmc_VERSION})")
