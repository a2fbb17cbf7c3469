# The documentation's worked example of a user diagram in C++; the test suite runs it.
add_executable(custom_diagram_example custom_diagram.cpp)
target_link_libraries(custom_diagram_example PRIVATE idlearn_diagrams idlearn_plants idlearn_blocks idlearn_solvers)
idlearn_executable(custom_diagram_example)
add_test(NAME docs.custom_diagram_example COMMAND custom_diagram_example)
