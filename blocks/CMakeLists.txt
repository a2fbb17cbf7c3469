# Layer 3: leaf blocks (blocks/*.cpp) and the models they use that are not blocks (blocks/models/).
idlearn_library(blocks blocks)
file(GLOB IDLEARN_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/*.cpp)
target_sources(idlearn_blocks PRIVATE ${IDLEARN_MODEL_SOURCES})
target_link_libraries(idlearn_blocks PUBLIC idlearn_framework)
