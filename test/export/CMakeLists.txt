# terrastat export round trips (docs/export.md): maps made by `terrastat simulate` + `replay`
# (once, the export_maps fixture) are exported, then read back by readers that share no
# code with the writers — Python's standard library for CSV/PCD/PLY, GDAL (gdalinfo,
# gdal_translate) for the GeoTIFF — and compared with the same maps loaded through the
# library (export_dump). Each round trip has negative controls: a mutated reference the
# checker must reject (those tests pass only when it does).
add_executable(export_dump export_dump.cpp)
terrastat_target(export_dump)
target_link_libraries(export_dump PRIVATE terrastat_core terrastat_hal_storage)

find_program(TERRASTAT_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TERRASTAT_SYSTEM_PYTHON3)
  find_program(TERRASTAT_SYSTEM_PYTHON3 python3)
endif()
set(maps ${CMAKE_CURRENT_BINARY_DIR}/maps)
set(run ${TERRASTAT_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/export_check.py
    $<TARGET_FILE:terrastat> $<TARGET_FILE:export_dump> ${maps})
# Cross builds run our binaries through the emulator (a ;-list, passed with |).
string(REPLACE ";" "|" emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")

add_test(NAME export_maps COMMAND ${run} ${maps} maps)
set(tests export_maps)
set(parts points cli)
if(TERRASTAT_HAVE_GEOTIFF)
  list(APPEND parts geotiff geocrs)
endif()
foreach(part IN LISTS parts)
  add_test(NAME export_${part} COMMAND ${run} ${CMAKE_CURRENT_BINARY_DIR}/${part} ${part})
  list(APPEND tests export_${part})
  if(part STREQUAL "geocrs")
    # Negative control: the geodetic origin's latitude moved by 1e-6 degree (0.11 m).
    set(name export_geocrs_mutant_geodetic)
    add_test(NAME ${name} COMMAND ${run} ${CMAKE_CURRENT_BINARY_DIR}/geocrs_geodetic geocrs
                                  --mutate geodetic)
    list(APPEND tests ${name})
  elseif(NOT part STREQUAL "cli")
    # Negative controls: one reference value changed, or the grid's origin moved by a cell.
    foreach(mutation value origin)
      set(name export_${part}_mutant_${mutation})
      add_test(NAME ${name} COMMAND ${run} ${CMAKE_CURRENT_BINARY_DIR}/${part}_${mutation}
                                    ${part} --mutate ${mutation})
      list(APPEND tests ${name})
    endforeach()
  endif()
endforeach()
# OPENBLAS_NUM_THREADS=1 as in every test (threaded OpenBLAS spins under qemu-user).
set_tests_properties(${tests} PROPERTIES LABELS "export;cli" TIMEOUT 120 SKIP_RETURN_CODE 77
                     ENVIRONMENT "TERRASTAT_TEST_EMULATOR=${emulator};OPENBLAS_NUM_THREADS=1")
# Simulating and replaying take ~1 s natively, about a minute each under qemu-aarch64.
set_tests_properties(export_maps PROPERTIES FIXTURES_SETUP export_maps TIMEOUT 600)
list(REMOVE_ITEM tests export_maps)
set_tests_properties(${tests} PROPERTIES FIXTURES_REQUIRED export_maps)
