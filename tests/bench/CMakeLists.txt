# Each tests/bench/*_bench.cpp is a Google Benchmark program at build/bin/<name> (scripts/run_benchmarks.sh runs
# them all). Each one also runs once briefly as a ctest, bench.<name>.smoke: one small case (the filter below,
# a tiny --benchmark_min_time), no timing assertion; a program without a filter here only lists its cases.
set(IDLEARN_BENCH_SMOKE_gp_solver_bench "BM_GpJointTick/N:25/D:21")
set(IDLEARN_BENCH_SMOKE_gp_tick_bench "BM_Gp(Reference|Block)Tick/joints:7/N:25/")
set(IDLEARN_BENCH_SMOKE_integrator_bench "BM_CoupledPendulums1ms/arkode")
set(IDLEARN_BENCH_SMOKE_kuka_controller_tick_bench "BM_KukaControllerTick/GP\\+CONST/N:50/min_time")
set(IDLEARN_BENCH_SMOKE_kuka_plant_bench "KukaPlantStep/arkode_dp_1e-7")
set(IDLEARN_BENCH_SMOKE_memory_bandwidth_bench "BM_StreamRead$")
set(IDLEARN_BENCH_SMOKE_planar_tick_bench "BM_PlanarTick/2")
set(IDLEARN_BENCH_SMOKE_rbd_feedforward_bench "BM_RbdModelTorque")
set(IDLEARN_BENCH_SMOKE_worker_pool_bench "BM_SevenJointTasksBackToBack")

file(GLOB IDLEARN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${IDLEARN_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE idlearn::idlearn benchmark::benchmark_main)
  idlearn_executable(${name})
  if(IDLEARN_BUILD_TESTS)
    if(DEFINED IDLEARN_BENCH_SMOKE_${name})
      add_test(NAME bench.${name}.smoke COMMAND ${name} "--benchmark_filter=${IDLEARN_BENCH_SMOKE_${name}}"
                                                --benchmark_min_time=0.001)
      # A filter matching nothing makes the program print "Failed to match any benchmarks" and exit 0.
      set_tests_properties(bench.${name}.smoke PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "Failed to match")
    else()
      add_test(NAME bench.${name}.smoke COMMAND ${name} --benchmark_list_tests=true)
    endif()
  endif()
endforeach()
