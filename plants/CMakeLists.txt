file(GLOB IDLEARN_PLANTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(idlearn_plants STATIC ${IDLEARN_PLANTS_SOURCES})
target_link_libraries(idlearn_plants PUBLIC idlearn_blocks PRIVATE SimTKsimbody)
# Simbody headers are included only by plants/*.cpp (never by a header); these TUs keep NDEBUG off.
idlearn_configure(idlearn_plants SIMBODY)
