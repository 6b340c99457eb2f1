# sched: the rate-monotonic executive and its lock-free primitives. Depends on core's types
# at most.
file(GLOB_RECURSE TERRASTAT_SCHED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TERRASTAT_SCHED_SOURCES)
  add_library(terrastat_sched STATIC ${TERRASTAT_SCHED_SOURCES})
  terrastat_target(terrastat_sched)
  target_link_libraries(terrastat_sched PUBLIC terrastat_core Threads::Threads)
else()
  add_library(terrastat_sched INTERFACE)
  target_include_directories(terrastat_sched INTERFACE ${PROJECT_SOURCE_DIR})
endif()
