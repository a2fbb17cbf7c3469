# Configured and built by ndebug_rule_test.cmake once per build type, with the project's own build-type
# and target rules: each source stops the build with #error if NDEBUG is not as the rule says.
cmake_minimum_required(VERSION 3.22)
project(idlearn_ndebug_rule LANGUAGES CXX)
include(${IDLEARN_SOURCE_DIR}/cmake/IdlearnBuildTypes.cmake)
include(${IDLEARN_SOURCE_DIR}/cmake/IdlearnTarget.cmake)

# A target of this tree whose sources include Simbody headers (as idlearn_plants): never NDEBUG.
add_executable(simbody_target expect_no_ndebug.cpp)
idlearn_executable(simbody_target SIMBODY)

# A consumer of idlearn::simbody (the same rule as an INTERFACE target), even one that defines NDEBUG.
add_library(simbody_interface INTERFACE)
idlearn_simbody_ndebug_rule(simbody_interface INTERFACE)
add_executable(simbody_consumer expect_no_ndebug.cpp)
target_compile_definitions(simbody_consumer PRIVATE NDEBUG)
target_link_libraries(simbody_consumer PRIVATE simbody_interface)

# Every other target: NDEBUG except in Debug.
add_executable(other_target expect_ndebug_unless_debug.cpp)
idlearn_executable(other_target)
target_compile_definitions(other_target PRIVATE IDLEARN_EXPECT_NDEBUG=$<IF:$<CONFIG:Debug>,0,1>)
