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
# The factor kernels' AVX-512 path (whose target implies FMA) must keep the scalar loop's separate multiply
# and add, as the SSE2 and AVX2 paths do by construction: no contraction in this file.
set_source_files_properties(factor_update_kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
