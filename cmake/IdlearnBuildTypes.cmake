# Build types (docs/build_types.md). Release is the default and uses -O2; Debug, RelWithDebInfo and
# MinSizeRel keep CMake's flags. NDEBUG is never set here for all targets: it is decided per target by
# idlearn_configure() (cmake/IdlearnTarget.cmake), because code that includes Simbody headers must be
# compiled without it in every build type.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type: Release (default), Debug, RelWithDebInfo or MinSizeRel"
      FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
