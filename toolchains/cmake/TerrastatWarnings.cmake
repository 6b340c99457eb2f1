# One warning set for every first-party target. Third-party headers come in through
# imported targets, which CMake marks SYSTEM, so they do not trip these.
add_library(terrastat_warnings INTERFACE)
target_compile_options(terrastat_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow
  -Wold-style-cast -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-qual
  -Wformat=2 -Wimplicit-fallthrough -Wmissing-declarations -Wundef
  $<$<BOOL:${TERRASTAT_WERROR}>:-Werror>)

# Apply the project's warnings and include root to a first-party target.
function(terrastat_target target)
  target_link_libraries(${target} PRIVATE terrastat_warnings)
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
endfunction()

# Link flags every first-party binary gets (-z now, -z relro).
include(TerrastatLinking)
