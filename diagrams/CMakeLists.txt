# Framework diagram layer (builder, diagram, simulator), provided scenarios and the command-line runner.
file(GLOB IDLEARN_DIAGRAMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER IDLEARN_DIAGRAMS_SOURCES EXCLUDE REGEX ".*/idlearn_main\\.cpp$")
add_library(idlearn_diagrams STATIC ${IDLEARN_DIAGRAMS_SOURCES})
target_link_libraries(idlearn_diagrams PUBLIC idlearn_plants idlearn_blocks idlearn_solvers
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json fmt::fmt)
idlearn_configure(idlearn_diagrams)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idlearn_main.cpp)
  add_executable(idlearn ${CMAKE_CURRENT_SOURCE_DIR}/idlearn_main.cpp)
  target_link_libraries(idlearn PRIVATE idlearn_diagrams CLI11::CLI11 fmt::fmt)
  idlearn_executable(idlearn)
endif()

# The provided scenarios are compiled into the library so `idlearn run` works without a source tree.
file(GLOB IDLEARN_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.yaml)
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
target_sources(idlearn_diagrams PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
