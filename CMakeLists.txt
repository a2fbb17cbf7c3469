cmake_minimum_required(VERSION 3.22)
project(idlearn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 everywhere; NDEBUG is added per target (never for code that includes Simbody headers, see
# docs/architecture.md "Build flags").
set(CMAKE_CXX_FLAGS_RELEASE "-O2")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Simbody CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED COMPONENTS cvode arkode nvecserial sunlinsoldense sunmatrixdense
             sunnonlinsolfixedpoint)
find_package(Ceres CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)

include(cmake/IdlearnTarget.cmake)
enable_testing()

add_subdirectory(solvers)
add_subdirectory(blocks)
add_subdirectory(plants)
add_subdirectory(diagrams)
add_subdirectory(docs/examples)
add_subdirectory(tests)
