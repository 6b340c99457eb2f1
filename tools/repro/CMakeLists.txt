# The reproduction of the paper's experiments and the detector scoreboard
# (`terrastat reproduce`, docs/reproduction.md).
file(GLOB TERRASTAT_REPRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(terrastat_repro STATIC ${TERRASTAT_REPRO_SOURCES})
terrastat_target(terrastat_repro)
target_link_libraries(terrastat_repro PUBLIC terrastat_sim terrastat_render terrastat_core
                      PRIVATE terrastat_hal_storage)
target_compile_definitions(terrastat_repro
                           PUBLIC TERRASTAT_WORLDS_DIR="${PROJECT_SOURCE_DIR}/tools/sim/worlds")
