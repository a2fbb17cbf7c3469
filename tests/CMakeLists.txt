# idlearn_tests: every tests/*_test.cpp, the tests of the library layers (one link instead of dozens
# keeps CI fast). idlearn_cli_tests: tests/cli/*_test.cpp, the tests of the command-line application,
# compiled with the application's sources (they are in no library).
file(GLOB IDLEARN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(idlearn_tests ${IDLEARN_TEST_SOURCES} ${PROJECT_SOURCE_DIR}/diagrams/cli/heap_allocation_counter.cpp)
target_link_libraries(idlearn_tests PRIVATE idlearn::idlearn GTest::gtest_main)
idlearn_executable(idlearn_tests)
include(GoogleTest)
# Under LeakSanitizer, third-party leaks we cannot fix are suppressed by name (cmake/lsan_suppressions.txt).
set(IDLEARN_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/cmake/lsan_suppressions.txt")
gtest_discover_tests(idlearn_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${IDLEARN_TEST_ENVIRONMENT}")

if(IDLEARN_BUILD_APPS)
  file(GLOB IDLEARN_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
  add_executable(idlearn_cli_tests ${IDLEARN_CLI_TEST_SOURCES} ${IDLEARN_CLI_SOURCES})
  target_include_directories(idlearn_cli_tests PRIVATE ${PROJECT_BINARY_DIR})
  target_link_libraries(idlearn_cli_tests PRIVATE ${IDLEARN_CLI_LIBRARIES} GTest::gtest_main)
  # idlearn_cli_test.cpp runs the built program (IDLEARN_BINARY_DIR/bin/idlearn).
  add_dependencies(idlearn_cli_tests idlearn)
  target_compile_definitions(idlearn_cli_tests PRIVATE IDLEARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             IDLEARN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  idlearn_executable(idlearn_cli_tests)
  gtest_discover_tests(idlearn_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT
                       "${IDLEARN_TEST_ENVIRONMENT}")
endif()

# The layering rule: no include from a lower layer to a higher one.
add_test(NAME layering.no_upward_includes COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Formatting: every C++ file as Debian's clang-format makes it with .clang-format.
add_test(NAME format.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Without GTest and Google Benchmark: the libraries and the program configure when tests and benchmarks are
# off (both packages hidden from find_package to prove it).
add_test(NAME cmake.configures_without_test_packages
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/no_test_packages
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/configure_without_test_packages.cmake)
# The NDEBUG rule for Simbody in Debug, Release, RelWithDebInfo and MinSizeRel (a tiny project built in each).
add_test(NAME cmake.ndebug_rule_all_build_types
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/ndebug_rule
                 -DCMAKE_GENERATOR=${CMAKE_GENERATOR} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ndebug_rule_test.cmake)
# IDLEARN_SANITIZE: a bad value stops the configuration with the option and the allowed values.
add_test(NAME cmake.sanitize_option_rejects_bad_values
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/sanitize_option
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitize_option_test.cmake)
