# The dependencies of the library layers. idlearnConfig.cmake finds the same packages for consumers
# (keep the two lists in step).
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Simbody CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED COMPONENTS cvode arkode nvecserial sunlinsoldense sunmatrixdense
             sunnonlinsolfixedpoint)
# Ceres (the rigid-body parameter fit in solvers/, static libceres.a; "Could NOT find METIS" is harmless).
find_package(Ceres CONFIG REQUIRED)
# URDF robots (plants/urdf_chain_reader.cpp only): target urdfdom::urdfdom_model.
find_package(urdfdom CONFIG REQUIRED)
