# IDLEARN_SANITIZE: build everything (libraries, tests, the application, benchmarks, examples) with the
# given sanitizers, a comma-separated list of address, undefined, thread and leak (thread cannot be
# combined with address or leak). Findings abort the program, so a finding fails its test: UBSan with
# -fno-sanitize-recover. The libraries' exported link options carry -fsanitize=... so a consumer of an
# instrumented installed package links the sanitizer runtimes. See docs/build_types.md.
set(IDLEARN_SANITIZE "" CACHE STRING
    "Sanitizers for every target, comma-separated: address, undefined, thread, leak (e.g. address,undefined)")

set(IDLEARN_SANITIZE_FLAGS "")
if(NOT IDLEARN_SANITIZE STREQUAL "")
  set(allowed address undefined thread leak)
  set(usage "allowed: a comma-separated list of address, undefined, thread, leak, each at most once, with thread \
not combined with address or leak (e.g. -DIDLEARN_SANITIZE=address,undefined)")
  string(REPLACE "," ";" requested "${IDLEARN_SANITIZE}")
  set(seen "")
  foreach(name IN LISTS requested)
    if(name STREQUAL "")
      message(FATAL_ERROR "IDLEARN_SANITIZE='${IDLEARN_SANITIZE}': empty entry; ${usage}")
    endif()
    if(NOT name IN_LIST allowed)
      message(FATAL_ERROR "IDLEARN_SANITIZE='${IDLEARN_SANITIZE}': unknown sanitizer '${name}'; ${usage}")
    endif()
    if(name IN_LIST seen)
      message(FATAL_ERROR "IDLEARN_SANITIZE='${IDLEARN_SANITIZE}': '${name}' given twice; ${usage}")
    endif()
    list(APPEND seen ${name})
  endforeach()
  if("thread" IN_LIST seen AND ("address" IN_LIST seen OR "leak" IN_LIST seen))
    message(FATAL_ERROR "IDLEARN_SANITIZE='${IDLEARN_SANITIZE}': thread cannot be combined with address or leak; \
${usage}")
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "IDLEARN_SANITIZE needs GCC or Clang (this is ${CMAKE_CXX_COMPILER_ID})")
  endif()

  list(JOIN seen "," sanitizers)
  set(IDLEARN_SANITIZE_FLAGS -fsanitize=${sanitizers})
  set(compile_flags ${IDLEARN_SANITIZE_FLAGS} -fno-omit-frame-pointer)
  if("undefined" IN_LIST seen)
    list(APPEND compile_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${compile_flags})
  add_link_options(${IDLEARN_SANITIZE_FLAGS})
  # These sanitizers replace malloc and free; diagrams/cli/heap_allocation_counter.cpp (the program's and the tests' counter) then counts through their
  # allocator hooks (compilers announce ASan and TSan themselves, LeakSanitizer alone not).
  if("address" IN_LIST seen OR "thread" IN_LIST seen OR "leak" IN_LIST seen)
    add_compile_definitions(IDLEARN_SANITIZER_ALLOCATOR)
  endif()
  message(STATUS "idlearn: sanitizers ${sanitizers} (compile: ${compile_flags})")
endif()
