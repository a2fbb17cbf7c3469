# The dependencies of the library layers. idlearnConfig.cmake finds the same packages for consumers
# (keep the two lists in step).
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Simbody CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED COMPONENTS cvode arkode nvecserial sunlinsoldense sunmatrixdense
             sunnonlinsolfixedpoint)
