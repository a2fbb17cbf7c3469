# Each tests/bench/*_bench.cpp is a Google Benchmark program at build/bin/<name>.
file(GLOB IDLEARN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${IDLEARN_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE idlearn::idlearn benchmark::benchmark_main)
  idlearn_executable(${name})
endforeach()
