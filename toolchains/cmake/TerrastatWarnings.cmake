# One warning set for every first-party target. Third-party headers come in through
# imported targets, which CMake marks SYSTEM, so they do not trip these.
add_library(terrastat_warnings INTERFACE)
target_compile_options(terrastat_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
  -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-qual
  -Wformat=2 -Wimplicit-fallthrough -Wmissing-declarations -Wundef
  $<$<BOOL:${TERRASTAT_WERROR}>:-Werror>)

# Apply the project's warnings and include root to a first-party target.
#
# Layering is enforced by the include path: a target's own include root holds only its own
# layer (a symbolic link in build/layers/<layer>/ to the source folder), and it sees another
# layer's headers only by linking that layer's library. So `#include "sched/..."` in core, or
# "hal/can/..." in hal/ins without the declared dependency, fails to build
# (test/layering proves it at configure time). Layers are the top folders, and each hal/
# device family on its own; tests sit above everything and keep the whole tree.
function(terrastat_layer_of dir out)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${dir})
  string(REPLACE "/" ";" parts "${rel}")
  list(GET parts 0 top)
  if(top STREQUAL "hal")
    list(LENGTH parts n)
    if(n GREATER 1)
      list(GET parts 1 sub)
      set(top "hal/${sub}")
    endif()
  endif()
  set(${out} ${top} PARENT_SCOPE)
endfunction()

function(terrastat_layer_root layer out)
  string(REPLACE "/" "_" flat "${layer}")
  set(root ${CMAKE_BINARY_DIR}/layers/${flat})
  if(NOT EXISTS ${root}/${layer})
    get_filename_component(parent ${root}/${layer} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${layer} ${root}/${layer} SYMBOLIC)
  endif()
  set(${out} ${root} PARENT_SCOPE)
endfunction()

#
# Both are build-tree only ($<BUILD_INTERFACE:...>): an installed library (core, exported by
# TerrastatInstall.cmake) names its installed include root instead and imposes no warning
# flags on its users.
function(terrastat_target target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:terrastat_warnings>)
  terrastat_layer_of(${CMAKE_CURRENT_SOURCE_DIR} layer)
  if(layer STREQUAL "test")
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  else()
    terrastat_layer_root(${layer} root)
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>)
  endif()
endfunction()

# Link flags every first-party binary gets (-z now, -z relro).
include(TerrastatLinking)
