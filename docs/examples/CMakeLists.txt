# The documentation's worked example of a user diagram in C++; the test suite runs it.
add_executable(custom_diagram_example custom_diagram.cpp)
target_link_libraries(custom_diagram_example PRIVATE idlearn::idlearn)
idlearn_executable(custom_diagram_example)
add_test(NAME docs.custom_diagram_example COMMAND custom_diagram_example)

# A project outside this tree: install idlearn into a temporary prefix, configure and build
# docs/examples/outside_project against it with only CMAKE_PREFIX_PATH, run it and check its output.
add_test(NAME docs.outside_project
         COMMAND ${CMAKE_COMMAND} -DIDLEARN_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/outside_project
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/outside_project_test
                 -DCMAKE_GENERATOR=${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/outside_project_test.cmake)
set_tests_properties(docs.outside_project PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
