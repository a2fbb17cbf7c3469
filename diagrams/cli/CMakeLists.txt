# The idlearn command-line application: scenario files (YAML), sweeps, reports, main. Application code is
# in no library target: its sources are compiled into the program and, for their unit tests, into
# idlearn_cli_tests (tests/cli/).
file(GLOB IDLEARN_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER IDLEARN_CLI_SOURCES EXCLUDE REGEX ".*/idlearn_main\\.cpp$")

# The provided scenarios are compiled into the program so `idlearn run` works without a source tree.
file(GLOB IDLEARN_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/diagrams/scenarios/*.yaml)
set(IDLEARN_SCENARIO_ENTRIES "")
foreach(scenario_file ${IDLEARN_SCENARIO_FILES})
  get_filename_component(scenario_name ${scenario_file} NAME_WE)
  file(READ ${scenario_file} scenario_text)
  string(APPEND IDLEARN_SCENARIO_ENTRIES
         "    {\"${scenario_name}\", R\"idlearn_yaml(${scenario_text})idlearn_yaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scenario_file})
endforeach()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/embedded_scenarios.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp @ONLY)
list(APPEND IDLEARN_CLI_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
set(IDLEARN_CLI_SOURCES ${IDLEARN_CLI_SOURCES} PARENT_SCOPE)
set(IDLEARN_CLI_LIBRARIES idlearn::scenarios yaml-cpp nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11)
set(IDLEARN_CLI_LIBRARIES ${IDLEARN_CLI_LIBRARIES} PARENT_SCOPE)

add_executable(idlearn ${CMAKE_CURRENT_SOURCE_DIR}/idlearn_main.cpp ${IDLEARN_CLI_SOURCES})
target_link_libraries(idlearn PRIVATE ${IDLEARN_CLI_LIBRARIES})
idlearn_executable(idlearn)
