# Runs act_vehicle_sim with one bad option: it must exit 1 and name the option on stderr.
#   cmake -DSIM=... -DOPT=--latency -DVAL=nan -P expect_reject.cmake
execute_process(COMMAND ${SIM} ${OPT} ${VAL} --duration 0.1 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "act_vehicle_sim ${OPT} ${VAL}: exit ${rc}, expected 1 (${err})")
endif()
string(FIND "${err}" "act_vehicle_sim: ${OPT}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "act_vehicle_sim ${OPT} ${VAL}: the message does not name ${OPT}: ${err}")
endif()
message("rejected as expected: ${err}")
