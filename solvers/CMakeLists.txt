file(GLOB IDLEARN_SOLVERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(idlearn_solvers STATIC ${IDLEARN_SOLVERS_SOURCES})
target_include_directories(idlearn_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(idlearn_solvers PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_static SUNDIALS::cvode_static SUNDIALS::nvecserial_static
          SUNDIALS::sunlinsoldense_static SUNDIALS::sunmatrixdense_static
          SUNDIALS::sunnonlinsolfixedpoint_static)
idlearn_configure(idlearn_solvers)
