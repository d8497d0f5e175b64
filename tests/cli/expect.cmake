# Runs COMMAND (a ;-list) and checks its exit status (EXIT: zero / nonzero) and that
# its combined output contains EXPECT. Used for the CLI's error messages.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(EXIT STREQUAL "nonzero" AND status EQUAL 0)
  message(FATAL_ERROR "expected a failure exit, got 0; output:\n${all}")
elseif(EXIT STREQUAL "zero" AND NOT status EQUAL 0)
  message(FATAL_ERROR "expected success, got ${status}; output:\n${all}")
endif()
string(FIND "${all}" "${EXPECT}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "output does not contain '${EXPECT}':\n${all}")
endif()
