# Run by ctest (cmake.sanitize_option_rejects_bad_values): configuring with a bad IDLEARN_SANITIZE stops
# with an error that names the option and the allowed values.
foreach(value "bogus" "address,thread" "address,,undefined" "undefined,undefined")
  file(REMOVE_RECURSE ${WORK_DIR})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -DIDLEARN_SANITIZE=${value}
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE "\n" " " err_line "${err}")
  string(REGEX REPLACE " +" " " err_line "${err_line}")
  if(code EQUAL 0)
    message(FATAL_ERROR "IDLEARN_SANITIZE=${value} was accepted")
  endif()
  if(NOT err_line MATCHES "IDLEARN_SANITIZE='${value}'" OR NOT err_line MATCHES "allowed: a comma-separated list of address, undefined, thread, leak")
    message(FATAL_ERROR "IDLEARN_SANITIZE=${value}: the error does not name the option and the allowed values:\n${err}")
  endif()
  message(STATUS "IDLEARN_SANITIZE=${value} rejected")
endforeach()
file(REMOVE_RECURSE ${WORK_DIR})
