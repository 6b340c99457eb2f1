# The `terrastat` command-line tool. Each subcommand is one file cmd_<name>.cpp that
# registers itself (command.hpp), so areas add commands without touching a shared list.
file(GLOB TERRASTAT_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(terrastat main.cpp command.cpp args.cpp config_options.cpp map_images.cpp ${TERRASTAT_CLI_COMMANDS})
terrastat_target(terrastat)
target_link_libraries(terrastat PRIVATE terrastat_tools_libs)
