# libgpiod 1.6: output lines, input lines with timestamped edge events, busy lines reported.
add_library(terrastat_hal_gpio STATIC gpio_status.cpp gpio_chip.cpp gpio_line.cpp)
terrastat_target(terrastat_hal_gpio)
target_link_libraries(terrastat_hal_gpio PUBLIC terrastat_core PRIVATE PkgConfig::LIBGPIOD)
