# cmake -DREADELF=... -DBINARY=... -P check_link_flags.cmake
# Fails unless BINARY was linked with -z now (BIND_NOW / FLAGS_1 NOW in the dynamic
# section) and -z relro (a GNU_RELRO segment).
execute_process(COMMAND ${READELF} -W -d ${BINARY} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc1)
execute_process(COMMAND ${READELF} -W -l ${BINARY} OUTPUT_VARIABLE seg RESULT_VARIABLE rc2)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "readelf failed on ${BINARY}")
endif()
if(NOT dyn MATCHES "BIND_NOW" AND NOT dyn MATCHES "Flags:[^\n]* NOW")
  message(FATAL_ERROR "${BINARY}: not linked with -z now (no BIND_NOW)")
endif()
if(NOT seg MATCHES "GNU_RELRO")
  message(FATAL_ERROR "${BINARY}: not linked with -z relro (no GNU_RELRO)")
endif()
message(STATUS "${BINARY}: -z now, -z relro")
