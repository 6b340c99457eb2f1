# Code generation level. Native x86-64 builds use x86-64-v3 (AVX2, FMA: every x86 machine
# this project has met since 2013) when the build host runs it, checked here rather than
# assumed, so a build never emits instructions its own tests cannot run. Cross builds keep
# the toolchain's default (the aarch64 ECU: Armv8-A, where NEON and FMA are baseline).
# FMA contraction is allowed everywhere (-std=c++20 otherwise turns it off in GCC): a fused
# multiply-add is more accurate than the pair it replaces.
option(TERRASTAT_X86_V3 "Build for x86-64-v3 when the host supports it" ON)
add_compile_options(-ffp-contract=fast)
if(TERRASTAT_X86_V3 AND NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(_probe ${CMAKE_BINARY_DIR}/cpu_level_probe.cpp)
  file(WRITE ${_probe} "int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") && __builtin_cpu_supports(\"bmi2\") ? 0 : 1; }\n")
  try_run(_run_result _compile_result ${CMAKE_BINARY_DIR}/cpu_level_probe SOURCES ${_probe})
  if(_compile_result AND _run_result EQUAL 0)
    add_compile_options(-march=x86-64-v3)
    message(STATUS "terrastat: host runs x86-64-v3, building for it")
  else()
    message(STATUS "terrastat: host lacks AVX2/FMA/BMI2, building for baseline x86-64")
  endif()
endif()
