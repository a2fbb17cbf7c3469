# idlearn_set_warnings(target [SIMBODY]): project warning flags; NDEBUG unless the target includes Simbody
# headers (Debian's Simbody is built without NDEBUG and its State layout depends on it).
function(idlearn_configure target)
  cmake_parse_arguments(ARG "SIMBODY" "" "" ${ARGN})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(NOT ARG_SIMBODY)
    target_compile_definitions(${target} PRIVATE $<$<CONFIG:Release>:NDEBUG>)
  endif()
endfunction()

# Executables link SUNDIALS 6 statically while libSimTKmath.so exports an older bundled SUNDIALS API;
# keep the static archive's symbols out of the dynamic symbol table so neither resolves to the other.
function(idlearn_executable target)
  idlearn_configure(${target} ${ARGN})
  target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL")
endfunction()
