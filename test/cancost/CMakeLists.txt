# The CAN cost-cell protocol: E2E vectors, bits on the wire, round trip encoder -> receiver,
# receiver faults, bus load; the DBC against canmatrix (python3-canmatrix; skipped, exit 77,
# when it is not installed).
terrastat_add_test(cancost_tests
  SOURCES e2e_test.cpp round_trip_test.cpp receiver_fault_test.cpp bus_load_test.cpp
  LIBS terrastat_cancost terrastat_cancost_rx terrastat_core
  LABELS cancost)
