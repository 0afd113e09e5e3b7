# Hokuyo SCIP 2.0 codec sources of orbit_hal (hal/include/orbit/hal/scip/): encodings, checksum,
# command encoders, the reply parser and the scan -> metres conversion.
target_sources(orbit_hal PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/scip/scip_codec.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/scip/scip_parser.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/scip/scip_scan.cpp
)
# The serial set-up and the synchronous driver (start-up sequence, streaming, stall/unplug).
target_sources(orbit_hal PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/src/scip/scip_serial.cpp
  ${CMAKE_CURRENT_LIST_DIR}/src/scip/scip_device.cpp
)
