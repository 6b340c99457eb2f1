# Host-side tests of the libgpiod wrapper; real lines (gpio-sim) are in test/vm.
terrastat_add_test(gpio_tests SOURCES gpio_host_test.cpp LIBS terrastat_hal_gpio LABELS gpio)
