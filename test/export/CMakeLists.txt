# terrastat export round trips (docs/export.md): maps made by `terrastat simulate` + `replay`
# are exported, then read back by readers that share no code with the writers — Python's
# standard library for CSV/PCD/PLY, GDAL (gdalinfo, gdal_translate) for the GeoTIFF — and
# compared with the same maps loaded through the library (export_dump). Each check has a
# negative control: a mutated reference the checker must reject.
add_executable(export_dump export_dump.cpp)
terrastat_target(export_dump)
target_link_libraries(export_dump PRIVATE terrastat_core terrastat_hal_storage)

find_program(TERRASTAT_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TERRASTAT_SYSTEM_PYTHON3)
  find_program(TERRASTAT_SYSTEM_PYTHON3 python3)
endif()
set(check ${CMAKE_CURRENT_SOURCE_DIR}/export_check.py)
set(run ${TERRASTAT_SYSTEM_PYTHON3} ${check} $<TARGET_FILE:terrastat> $<TARGET_FILE:export_dump>)

set(parts points cli)
if(TERRASTAT_HAVE_GEOTIFF)
  list(APPEND parts geotiff)
endif()
foreach(part IN LISTS parts)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/${part})
  add_test(NAME export_${part} COMMAND ${run} ${dir} ${part})
  set_tests_properties(export_${part} PROPERTIES LABELS "export;cli" TIMEOUT 120
                       SKIP_RETURN_CODE 77)
endforeach()
# Negative controls: one reference value changed, or the grid's origin moved by a cell;
# the round trip must then fail (the checker exits 1, anything else fails the control).
foreach(part points geotiff)
  if(part IN_LIST parts)
    foreach(mutation value origin)
      set(dir ${CMAKE_CURRENT_BINARY_DIR}/${part}_${mutation})
      add_test(NAME export_${part}_mutant_${mutation}
               COMMAND ${run} ${dir} ${part} --mutate ${mutation})
      set_tests_properties(export_${part}_mutant_${mutation} PROPERTIES
                           LABELS "export;cli" TIMEOUT 120)
    endforeach()
  endif()
endforeach()
