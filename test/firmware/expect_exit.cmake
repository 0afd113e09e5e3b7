# Runs CMD with ARGS ("|"-separated, since ";" would split the add_test argument) and checks its
# exit code (EXPECT_RC) and its whole stderr, stripped (EXPECT_STDERR).
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${CMD} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(STRIP "${err}" err)
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}; stderr: ${err}")
endif()
if(NOT err STREQUAL EXPECT_STDERR)
  message(FATAL_ERROR "stderr\n  '${err}'\nexpected\n  '${EXPECT_STDERR}'")
endif()
