# config: parse and validate terrastat.toml into the parameter structs of every layer
# (core, sched, hal through the pipeline's); toml++; nothing below it reads files.
file(GLOB TERRASTAT_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TERRASTAT_CONFIG_SOURCES)
  add_library(terrastat_config STATIC ${TERRASTAT_CONFIG_SOURCES})
  terrastat_target(terrastat_config)
  # Above the pipeline: it fills the parameter structs of every layer.
  target_link_libraries(terrastat_config PUBLIC terrastat_core terrastat_pipeline terrastat_cancost
                        PRIVATE PkgConfig::TOMLPP)
endif()
