# The `terrastat` command-line tool. Each subcommand is one file cmd_<name>.cpp that
# registers itself (command.hpp), so areas add commands without touching a shared list.
file(GLOB TERRASTAT_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(terrastat main.cpp command.cpp args.cpp report.cpp files.cpp memory_check.cpp
               config_option.cpp
               map_images.cpp
               ${TERRASTAT_CLI_COMMANDS})
target_compile_definitions(terrastat PRIVATE TERRASTAT_VERSION="${PROJECT_VERSION}")
terrastat_target(terrastat)
target_link_libraries(terrastat PRIVATE terrastat_tools_libs)
