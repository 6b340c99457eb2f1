# Code generation level. Native x86-64 builds use x86-64-v3 (AVX2, FMA: every x86 machine
# this project has met since 2013) when the build host runs it, checked here rather than
# assumed, so a build never emits instructions its own tests cannot run. Cross builds keep
# the toolchain's default (the aarch64 ECU: Armv8-A, where NEON and FMA are baseline).
# FMA contraction is allowed everywhere (-std=c++20 otherwise turns it off in GCC): a fused
# multiply-add is more accurate than the pair it replaces. With it, x86-64-v3 and aarch64
# compute the same published maps bit for bit (test/firmware checks a reference hash); a
# baseline x86-64 build has no FMA and computes different ones, so a host without
# AVX2/FMA/BMI2 fails the configure instead of silently building that: pass
# -DTERRASTAT_X86_V3=OFF to build it on purpose. TERRASTAT_CPU_LEVEL says what was chosen.
option(TERRASTAT_X86_V3 "Build for x86-64-v3 (required unless OFF: see above)" ON)
add_compile_options(-ffp-contract=fast)
set(TERRASTAT_CPU_LEVEL "toolchain-default")
if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT TERRASTAT_X86_V3)
  set(TERRASTAT_CPU_LEVEL "x86-64")
  message(WARNING "terrastat: baseline x86-64 on request: published maps differ from the reference")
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
                        "computes different maps; configure with -DTERRASTAT_X86_V3=OFF to "
                        "build one anyway.")
  endif()
endif()
