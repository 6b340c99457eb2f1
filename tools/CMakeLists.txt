# tools: the terrastat command-line tool, the simulator, the benchmarks.
# terrastat_tools_libs gathers every library of the layers below for the tools to link.
add_library(terrastat_tools_libs INTERFACE)
target_link_libraries(terrastat_tools_libs INTERFACE terrastat_core terrastat_sched terrastat_hal
                      terrastat_pipeline PkgConfig::LIBPNG)
if(TARGET terrastat_config)
  target_link_libraries(terrastat_tools_libs INTERFACE terrastat_config)
endif()
# The CAN cost receiver (core/cancost/rx) for terrastat can-decode.
target_link_libraries(terrastat_tools_libs INTERFACE terrastat_cancost_rx)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)
  target_link_libraries(terrastat_tools_libs INTERFACE terrastat_sim)
endif()
file(GLOB TERRASTAT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
if(TERRASTAT_RENDER_SOURCES)
  add_library(terrastat_render STATIC ${TERRASTAT_RENDER_SOURCES})
  terrastat_target(terrastat_render)
  target_link_libraries(terrastat_render PUBLIC terrastat_core PRIVATE PkgConfig::LIBPNG
                                                terrastat_hal_storage)
  target_link_libraries(terrastat_tools_libs INTERFACE terrastat_render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/repro/CMakeLists.txt)
  add_subdirectory(repro)
  target_link_libraries(terrastat_tools_libs INTERFACE terrastat_repro)
endif()
# Map exports (CSV, PCD, PLY, GeoTIFF) for terrastat export.
add_subdirectory(export)
target_link_libraries(terrastat_tools_libs INTERFACE terrastat_export)
# Other tools' point clouds and trajectories for terrastat ingest.
add_subdirectory(io)
target_link_libraries(terrastat_tools_libs INTERFACE terrastat_io)
add_subdirectory(terrastat)
add_subdirectory(bench)
