# config: parse and validate terrastat.toml into plain structs. Depends on core (for the
# parameter structs it fills) and toml++; nothing below it reads files.
file(GLOB TERRASTAT_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TERRASTAT_CONFIG_SOURCES)
  add_library(terrastat_config STATIC ${TERRASTAT_CONFIG_SOURCES})
  terrastat_target(terrastat_config)
  target_link_libraries(terrastat_config PUBLIC terrastat_core terrastat_cancost PRIVATE PkgConfig::TOMLPP)
endif()
