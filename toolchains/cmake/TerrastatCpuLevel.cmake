# Code generation level. Native x86-64 builds use x86-64-v3 (AVX2, FMA: every x86 machine
# this project has met since 2013) when the build host runs it, checked here rather than
# assumed, so a build never emits instructions its own tests cannot run. Cross builds keep
# the toolchain's default (the aarch64 ECU: Armv8-A, where NEON and FMA are baseline).
# FMA contraction is off everywhere (-ffp-contract=off, which is also what -std=c++20 means
# to GCC). Where the compiler may fuse a·b + c, its choice depends on the target, the
# optimisation level and the vectoriser's schedule, so the same source gave different
# published maps on x86-64-v3 and aarch64 (and at -O0): a cell whose P(O) lies on a
# quantisation edge rounds either way. Without contraction every +, −, ×, ÷ and sqrt is one
# IEEE-rounded operation on both ECU targets and at every -O level, so x86-64-v3, aarch64,
# Debug and the sanitizer builds publish the same maps bit for bit (test/firmware checks a
# reference hash in each). Code that wants a fused multiply-add writes std::fma, which is
# exactly rounded wherever it runs. A baseline x86-64 build (no AVX2/FMA/BMI2) is not checked
# against that reference, so a host without them fails the configure instead of silently
# building it: pass -DTERRASTAT_X86_V3=OFF to build it on purpose. TERRASTAT_CPU_LEVEL says
# what was chosen.
option(TERRASTAT_X86_V3 "Build for x86-64-v3 (required unless OFF: see above)" ON)
add_compile_options(-ffp-contract=off)
set(TERRASTAT_CPU_LEVEL "toolchain-default")
if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT TERRASTAT_X86_V3)
  set(TERRASTAT_CPU_LEVEL "x86-64")
  message(WARNING "terrastat: baseline x86-64 on request: not checked against the reference maps")
endif()
if(TERRASTAT_X86_V3 AND NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_probe ${CMAKE_BINARY_DIR}/cpu_level_probe.cpp)
  file(WRITE ${_probe} "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") && __builtin_cpu_supports(\"bmi2\") ? 0 : 1; }\n")
  try_run(_run_result _compile_result ${CMAKE_BINARY_DIR}/cpu_level_probe SOURCES ${_probe})
  if(_compile_result AND _run_result EQUAL 0)
    add_compile_options(-march=x86-64-v3)
    set(TERRASTAT_CPU_LEVEL "x86-64-v3")
    message(STATUS "terrastat: host runs x86-64-v3, building for it")
  else()
    message(FATAL_ERROR "terrastat: host lacks AVX2/FMA/BMI2 (x86-64-v3). A baseline build "
                        "is not checked against the reference maps; configure with -DTERRASTAT_X86_V3=OFF to "
                        "build one anyway.")
  endif()
endif()
