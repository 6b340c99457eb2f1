# Configure-time proof that the include path enforces the layering
# (toolchains/cmake/TerrastatWarnings.cmake): a layer's own include root compiles its own
# header (the positive control: the probe itself works) and refuses the header of a layer
# above it or beside it that it does not link. A wrong edge here fails the configure.
set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probes)
# "<layer>|<header it may include>|<header it must not see>"
set(_edges
  "core|core/common/time.hpp|sched/task.hpp"
  "core|core/common/time.hpp|hal/ins/pose_history.hpp"
  "sched|sched/task.hpp|hal/velodyne/decoder.hpp"
  "hal/velodyne|hal/velodyne/model.hpp|hal/ins/pose_history.hpp"
  "hal/ins|hal/ins/attitude.hpp|pipeline/stages.hpp"
  "pipeline|pipeline/clock_domains.hpp|config/config.hpp"
  "config|config/section_reader.hpp|firmware/task_set.hpp"
  "config|config/section_reader.hpp|tools/sim/scene.hpp")
set(_i 0)
foreach(edge IN LISTS _edges)
  string(REPLACE "|" ";" parts "${edge}")
  list(GET parts 0 layer)
  list(GET parts 1 own)
  list(GET parts 2 forbidden)
  terrastat_layer_root(${layer} root)
  set(_own_src ${_probe_dir}/own_${_i}.cpp)
  set(_bad_src ${_probe_dir}/bad_${_i}.cpp)
  # __has_include, so that only the include path is probed (not the header's own includes).
  file(WRITE ${_own_src} "#if !__has_include(\"${own}\")\n#error not visible\n#endif\nint main() { return 0; }\n")
  file(WRITE ${_bad_src} "#if __has_include(\"${forbidden}\")\n#error visible\n#endif\nint main() { return 0; }\n")
  try_compile(_own_ok ${_probe_dir}/own_build_${_i} SOURCES ${_own_src}
              CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${root}" CXX_STANDARD 20)
  try_compile(_bad_ok ${_probe_dir}/bad_build_${_i} SOURCES ${_bad_src}
              CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${root}" CXX_STANDARD 20)
  if(NOT _own_ok)
    message(FATAL_ERROR "layering probe broken: ${layer} cannot see its own ${own}")
  endif()
  if(NOT _bad_ok)
    message(FATAL_ERROR "layering: ${layer} can include ${forbidden} without linking its layer")
  endif()
  math(EXPR _i "${_i} + 1")
endforeach()
message(STATUS "terrastat: layering probes passed (${_i} edges)")
