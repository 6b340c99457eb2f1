terrastat_add_test(config_tests SOURCES config_test.cpp firmware_config_test.cpp
                   global_map_config_test.cpp LIBS terrastat_config LABELS config)
target_compile_definitions(config_tests PRIVATE TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml")
