# The CAN cost-cell protocol: E2E vectors, bits on the wire, round trip encoder -> receiver,
# receiver faults, bus load; the DBC against canmatrix (python3-canmatrix; skipped, exit 77,
# when it is not installed).
terrastat_add_test(cancost_config_tests
  SOURCES can_config_test.cpp
  LIBS terrastat_config
  LABELS cancost)
target_compile_definitions(cancost_config_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml")

terrastat_add_test(cancost_tests
  SOURCES e2e_test.cpp round_trip_test.cpp receiver_fault_test.cpp bus_load_test.cpp
          transmitter_test.cpp
  LIBS terrastat_hal_can terrastat_cancost terrastat_cancost_rx terrastat_core
  LABELS cancost)

# The DBC through canmatrix: the fixture writes a log through the transmitter and the
# values the inputs imply; dbc_check.py decodes and compares (exit 77 without canmatrix).
# Debian's python3-canmatrix lives in the system interpreter, not in a pyenv or venv one.
add_executable(cancost_dbc_fixture dbc_fixture.cpp)
terrastat_target(cancost_dbc_fixture)
target_link_libraries(cancost_dbc_fixture PRIVATE terrastat_hal_can terrastat_hal_storage
                                                  terrastat_cancost
                                                  terrastat_cancost_rx terrastat_core)
find_program(TERRASTAT_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TERRASTAT_SYSTEM_PYTHON3)
  find_program(TERRASTAT_SYSTEM_PYTHON3 python3)
endif()
set(TERRASTAT_DBC ${PROJECT_SOURCE_DIR}/core/cancost/terrastat_cost.dbc)
foreach(mode classic fd)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/dbc_${mode})
  file(MAKE_DIRECTORY ${dir})
  add_test(NAME cancost_dbc_${mode}
           COMMAND sh -c "$<TARGET_FILE:cancost_dbc_fixture> ${dir} ${mode} && ${TERRASTAT_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_check.py ${TERRASTAT_DBC} ${dir}")
  set_tests_properties(cancost_dbc_${mode} PROPERTIES LABELS "cancost;exec" SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
# Negative control: one corrupted expectation must make the check fail.
add_test(NAME cancost_dbc_mutant
         COMMAND sh -c "$<TARGET_FILE:cancost_dbc_fixture> ${CMAKE_CURRENT_BINARY_DIR}/dbc_classic classic && ${TERRASTAT_SYSTEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_check.py ${TERRASTAT_DBC} ${CMAKE_CURRENT_BINARY_DIR}/dbc_classic --mutate; test $? -eq 1")
set_tests_properties(cancost_dbc_mutant PROPERTIES LABELS "cancost;exec" TIMEOUT 120
                     DEPENDS cancost_dbc_classic RESOURCE_LOCK cancost_dbc_classic_dir)
set_tests_properties(cancost_dbc_classic PROPERTIES RESOURCE_LOCK cancost_dbc_classic_dir)

# The receiver links nothing: its archive has no undefined symbol (sanitizer hooks aside).
add_test(NAME cancost_rx_freestanding
         COMMAND sh -c "! nm -u $<TARGET_FILE:terrastat_cancost_rx> | grep -vE '^$|:$|__(asan|ubsan|sanitizer|tsan)|memcpy|memset|memmove'")
set_tests_properties(cancost_rx_freestanding PROPERTIES LABELS cancost)

# The two commands end to end: encode a random field, decode it (every snapshot complete);
# a log with a garbage line is refused with exit 1 and leaves no output behind.
set(cli_dir ${CMAKE_CURRENT_BINARY_DIR}/cli)
file(MAKE_DIRECTORY ${cli_dir})
add_test(NAME cancost_cli
         COMMAND sh -c "set -e; T=$<TARGET_FILE:terrastat>; D=${cli_dir}; rm -rf $D/*;
           $T can-encode --random 2 --cycles 20 --out $D/a.log > $D/enc.txt;
           $T can-decode $D/a.log --out $D/a > $D/dec.txt;
           grep -q 'snapshots:        20 complete, 0 partial' $D/dec.txt;
           grep -q 'cells/s' $D/enc.txt; test -s $D/a-cells.csv;
           head -5 $D/a.log > $D/b.log; echo 'not a frame' >> $D/b.log;
           if $T can-decode $D/b.log --out $D/b; then exit 1; fi; test ! -e $D/b-snapshots.csv;
           if $T can-encode --random 2 --out /nonexistent/x.log; then exit 1; fi;
           $T simulate --length 4 --out $D/s.tsq --quiet; $T replay $D/s.tsq --out $D/r --quiet;
           $T can-encode $D/r/traversability.tstat --cycles 20 --out $D/m.log > /dev/null;
           $T can-decode $D/m.log --out $D/m > /dev/null;
           known=$(awk -F, 'NR > 1 && $5 != 15' $D/m-cells.csv | wc -l); echo known $known;
           test $known -gt 100")
# The last case: a replay's map file, encoded and decoded, carries known cells (a defect
# sent every cell of a map file as unknown: the snapshot's cell spans were never set; only
# --random filled them). A count, not a cell-for-cell comparison.
set_tests_properties(cancost_cli PROPERTIES LABELS "cancost;exec" TIMEOUT 120)
