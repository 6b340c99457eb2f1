# The installed package (docs/library.md): core is installed into a scratch prefix and
# examples/consumer, a project outside this tree, is configured against it with
# find_package(terrastat), built and run (its own checks decide its exit status); the same
# program is also built through pkg-config (terrastat.pc). Negative control: against an
# empty prefix the consumer's configure must fail, so a pass cannot come from anything but
# the installed package. Label `install`.
set(TERRASTAT_INSTALL_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/scratch)
# The emulator is a ;-list (program and options); passed with | so it stays one argument.
string(REPLACE ";" "|" TERRASTAT_INSTALL_TEST_EMULATOR "${CMAKE_CROSSCOMPILING_EMULATOR}")
add_test(NAME install_package
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${CMAKE_BINARY_DIR}
                 -DSCRATCH=${TERRASTAT_INSTALL_TEST_DIR}
                 -DCONSUMER=${PROJECT_SOURCE_DIR}/examples/consumer
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER}
                 "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 "-DTOOLCHAIN=${CMAKE_TOOLCHAIN_FILE}"
                 "-DEMULATOR=${TERRASTAT_INSTALL_TEST_EMULATOR}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.cmake)
set_tests_properties(install_package PROPERTIES LABELS install TIMEOUT 300
                     ENVIRONMENT OPENBLAS_NUM_THREADS=1)
