# Runs CMD with ARGS ("|"-separated) and checks its exit code (EXPECT_RC) and that its stripped
# stderr matches EXPECT_STDERR_REGEX (a library's text inside a message varies by version).
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND ${CMD} ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 30)
string(STRIP "${err}" err)
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}; stderr: ${err}")
endif()
if(NOT err MATCHES "${EXPECT_STDERR_REGEX}")
  message(FATAL_ERROR "stderr\n  '${err}'\ndoes not match\n  '${EXPECT_STDERR_REGEX}'")
endif()
