# The `terrastat` command-line tool. Each subcommand is one file cmd_<name>.cpp that
# registers itself (command.hpp), so areas add commands without touching a shared list.
file(GLOB TERRASTAT_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(terrastat main.cpp command.cpp args.cpp report.cpp files.cpp memory_check.cpp can_decode_images.cpp ins_summary.cpp
               config_option.cpp completion.cpp can_recorder.cpp live_lidar.cpp live_ins.cpp live_can_ins.cpp can_ins_watch.cpp live_view.cpp novatel_capture.cpp
               map_images.cpp method_layers.cpp
               ${TERRASTAT_CLI_COMMANDS})
target_compile_definitions(terrastat PRIVATE TERRASTAT_VERSION="${PROJECT_VERSION}")
terrastat_target(terrastat)
target_link_libraries(terrastat PRIVATE terrastat_tools_libs PkgConfig::LIBPCAP PkgConfig::ZLIB)

# The bash completion script, generated from the built binary's own option tables
# (completion.hpp), and the binary itself, for `cmake --install`. Not when cross-compiling:
# the target's binary does not run on the build machine.
include(GNUInstallDirs)
if(NOT CMAKE_CROSSCOMPILING)
  add_custom_command(TARGET terrastat POST_BUILD
                     COMMAND $<TARGET_FILE:terrastat> --completion bash >
                             ${CMAKE_CURRENT_BINARY_DIR}/terrastat.bash-completion
                     VERBATIM)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/terrastat.bash-completion
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME terrastat
          COMPONENT terrastat_tools)
endif()
install(TARGETS terrastat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT terrastat_tools)
