# Run by ctest (cmake.configures_without_test_packages): configure SOURCE_DIR afresh in WORK_DIR with
# tests and benchmarks off and GTest and Google Benchmark hidden from find_package; fails if that does.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -DIDLEARN_BUILD_TESTS=OFF
                        -DIDLEARN_BUILD_BENCHMARKS=OFF -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "configuring without GTest and Google Benchmark failed:\n${out}\n${err}")
endif()
file(READ ${WORK_DIR}/CMakeCache.txt cache)
if(cache MATCHES "GTest_DIR:PATH=/" OR cache MATCHES "benchmark_DIR:PATH=/")
  message(FATAL_ERROR "GTest or Google Benchmark was found although hidden")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "configured without GTest and Google Benchmark")
