# Layer 1: pure numerics (integrators over SUNDIALS, GP regression, hyperparameter updates, statistics,
# recursive Newton-Euler dynamics, the rigid-body regressor and its Ceres parameter fit; Ceres appears in .cpp
# files only).
idlearn_library(solvers solvers)
target_link_libraries(idlearn_solvers PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_static SUNDIALS::cvode_static SUNDIALS::nvecserial_static
          SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static
          SUNDIALS::sunnonlinsolfixedpoint_static
          Ceres::ceres)
# SUNDIALS 6 is linked statically while libSimTKmath.so exports an older bundled SUNDIALS API: every
# program that links this library keeps the static archives' symbols out of its dynamic symbol table,
# so neither resolves to the other. INTERFACE, so it travels to consumers of the installed package.
target_link_options(idlearn_solvers INTERFACE "LINKER:--exclude-libs,ALL")
# The factor kernels' AVX-512 paths (whose target implies FMA) must keep the scalar loops' separate multiply
# and add, as the SSE2 and AVX2 paths of a build without FMA do: no contraction in that file. A build whose
# flags enable FMA everywhere (-march=native on an FMA machine) contracts every path and Eigen alike, and
# keeps the default.
include(CheckCXXSourceCompiles)
check_cxx_source_compiles("#ifndef __FMA__\n#error no FMA\n#endif\nint main() { return 0; }" IDLEARN_FLAGS_ENABLE_FMA)
if(NOT IDLEARN_FLAGS_ENABLE_FMA)
  set_source_files_properties(factor_update_kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
