# Layer 4: plants. Simbody headers are included only by plants/*.cpp (never by a header).
idlearn_library(plants plants SIMBODY)
target_link_libraries(idlearn_plants PUBLIC idlearn_blocks PRIVATE SimTKsimbody)

# For consumers who include Simbody headers themselves next to idlearn's: Simbody with the NDEBUG rule.
add_library(idlearn_simbody INTERFACE)
add_library(idlearn::simbody ALIAS idlearn_simbody)
set_target_properties(idlearn_simbody PROPERTIES EXPORT_NAME simbody)
target_link_libraries(idlearn_simbody INTERFACE SimTKsimbody)
target_compile_options(idlearn_simbody INTERFACE -UNDEBUG)
set_property(GLOBAL APPEND PROPERTY IDLEARN_LIBRARIES idlearn_simbody)
