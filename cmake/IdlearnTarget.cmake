# idlearn_configure(target [SIMBODY]): project warning flags, and the NDEBUG rule. Debian's Simbody is
# built without NDEBUG and the layout of its State classes depends on it, so a target whose sources
# include Simbody headers is compiled with -UNDEBUG in every build type (RelWithDebInfo and MinSizeRel
# add -DNDEBUG by default); other targets get NDEBUG in Release.
function(idlearn_configure target)
  cmake_parse_arguments(ARG "SIMBODY" "" "" ${ARGN})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(ARG_SIMBODY)
    target_compile_options(${target} PRIVATE -UNDEBUG)
  else()
    target_compile_definitions(${target} PRIVATE $<$<CONFIG:Release>:NDEBUG>)
  endif()
endfunction()

# idlearn_library(name folder [SIMBODY]): the static library of one layer, built from folder/*.cpp, with
# the alias idlearn::<name> (the name consumers of the installed package see).
function(idlearn_library name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.cpp)
  add_library(idlearn_${name} STATIC ${sources})
  add_library(idlearn::${name} ALIAS idlearn_${name})
  set_target_properties(idlearn_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(idlearn_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/idlearn>)
  idlearn_configure(idlearn_${name} ${ARGN})
  set_property(GLOBAL APPEND PROPERTY IDLEARN_LIBRARIES idlearn_${name})
endfunction()

# Executables of this tree (the application, tests, benchmarks, examples).
function(idlearn_executable target)
  idlearn_configure(${target} ${ARGN})
endfunction()
