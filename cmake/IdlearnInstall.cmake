# The installed package: headers under include/idlearn/ (with the generated umbrella <idlearn/idlearn.h>),
# the layer libraries, the idlearn program, the provided scenarios, and lib/cmake/idlearn/.
include(CMakePackageConfigHelpers)

# Public headers: every header of a library layer except those marked INTERNAL in their first lines
# (they include third-party headers such as Simbody's or SUNDIALS', and stay inside their layer).
set(IDLEARN_PUBLIC_HEADERS "")
foreach(folder solvers blocks/framework blocks blocks/models plants diagrams diagrams/planar diagrams/kuka)
  file(GLOB headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  foreach(header ${headers})
    file(STRINGS ${PROJECT_SOURCE_DIR}/${header} head LIMIT_COUNT 4)
    if(NOT head MATCHES "INTERNAL")
      list(APPEND IDLEARN_PUBLIC_HEADERS ${header})
    endif()
  endforeach()
endforeach()

set(IDLEARN_UMBRELLA_INCLUDES "")
foreach(header ${IDLEARN_PUBLIC_HEADERS})
  string(APPEND IDLEARN_UMBRELLA_INCLUDES "#include \"${header}\"\n")
  get_filename_component(header_dir ${header} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/idlearn/${header_dir})
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/idlearn.h.in ${PROJECT_BINARY_DIR}/include/idlearn/idlearn.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/idlearn/idlearn.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/idlearn)

get_property(IDLEARN_LIBRARY_TARGETS GLOBAL PROPERTY IDLEARN_LIBRARIES)
install(TARGETS ${IDLEARN_LIBRARY_TARGETS} EXPORT idlearnTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(IDLEARN_BUILD_APPS)
  install(TARGETS idlearn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
file(GLOB IDLEARN_SCENARIO_YAML CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/diagrams/scenarios/*.yaml)
install(FILES ${IDLEARN_SCENARIO_YAML} DESTINATION ${CMAKE_INSTALL_DATADIR}/idlearn/scenarios)
file(GLOB IDLEARN_ROBOT_MODELS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plants/models/*.urdf)
install(FILES ${IDLEARN_ROBOT_MODELS} DESTINATION ${CMAKE_INSTALL_DATADIR}/idlearn/models)

set(IDLEARN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/idlearn)
install(EXPORT idlearnTargets NAMESPACE idlearn:: DESTINATION ${IDLEARN_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/idlearnConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/idlearnConfig.cmake INSTALL_DESTINATION ${IDLEARN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/idlearnConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/idlearnConfig.cmake ${PROJECT_BINARY_DIR}/idlearnConfigVersion.cmake
        DESTINATION ${IDLEARN_CMAKE_DIR})
