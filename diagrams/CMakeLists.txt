# Layer 5: the provided scenario diagrams, each kind in its own folder with its config and key schema.
idlearn_library(scenarios diagrams)
file(GLOB IDLEARN_PLANAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planar/*.cpp)
target_sources(idlearn_scenarios PRIVATE ${IDLEARN_PLANAR_SOURCES})
file(GLOB IDLEARN_KUKA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kuka/*.cpp)
target_sources(idlearn_scenarios PRIVATE ${IDLEARN_KUKA_SOURCES})
target_link_libraries(idlearn_scenarios PUBLIC idlearn_plants)

# The umbrella target: every layer.
add_library(idlearn_idlearn INTERFACE)
add_library(idlearn::idlearn ALIAS idlearn_idlearn)
set_target_properties(idlearn_idlearn PROPERTIES EXPORT_NAME idlearn)
target_link_libraries(idlearn_idlearn INTERFACE idlearn_scenarios idlearn_plants idlearn_blocks idlearn_framework
                      idlearn_solvers)
target_include_directories(idlearn_idlearn INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_property(GLOBAL APPEND PROPERTY IDLEARN_LIBRARIES idlearn_idlearn)
