# One test executable holds every tests/*_test.cpp (one link instead of dozens keeps CI fast).
file(GLOB IDLEARN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(idlearn_tests ${IDLEARN_TEST_SOURCES} allocation_counter.cpp)
target_link_libraries(idlearn_tests PRIVATE idlearn_diagrams idlearn_plants idlearn_blocks idlearn_solvers
                      GTest::gtest_main nlohmann_json::nlohmann_json)
# idlearn_cli_test.cpp runs the built command-line program (IDLEARN_BINARY_DIR/bin/idlearn).
add_dependencies(idlearn_tests idlearn)
target_compile_definitions(idlearn_tests PRIVATE IDLEARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           IDLEARN_BINARY_DIR="${PROJECT_BINARY_DIR}")
idlearn_executable(idlearn_tests)
include(GoogleTest)
gtest_discover_tests(idlearn_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_subdirectory(bench)
