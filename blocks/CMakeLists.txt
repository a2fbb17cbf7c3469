file(GLOB IDLEARN_BLOCKS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(idlearn_blocks STATIC ${IDLEARN_BLOCKS_SOURCES})
target_link_libraries(idlearn_blocks PUBLIC idlearn_solvers)
idlearn_configure(idlearn_blocks)
