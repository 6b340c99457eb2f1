# Cross-compiling for the ECU (aarch64, Debian 12). Compiler: crossbuild-essential-arm64.
# Libraries: Debian's arm64 packages installed multiarch on the build host
# (tools/scripts/install-deps.sh cross), so they live in /usr/lib/aarch64-linux-gnu and the
# headers in /usr/include; architecture-independent ones (Eigen, Catch2) are shared.
# Tests run through qemu-user (CMAKE_CROSSCOMPILING_EMULATOR); threaded OpenBLAS spins
# under qemu-user, so the test environment sets OPENBLAS_NUM_THREADS=1.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Multiarch: the target's libraries are in the host's own prefix, under the triplet folder.
# Programs (pkg-config, tools) come from the host; libraries only from the aarch64 folders.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu
    /usr/include/x86_64-linux-gnu)

# pkg-config must read the arm64 .pc files only (and the architecture-independent ones).
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

find_program(TERRASTAT_QEMU_AARCH64 qemu-aarch64)
if(TERRASTAT_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${TERRASTAT_QEMU_AARCH64};-L;/usr/aarch64-linux-gnu"
      CACHE STRING "Runs aarch64 test binaries on the build host")
endif()
