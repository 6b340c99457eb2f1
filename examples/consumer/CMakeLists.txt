# An example program outside the terrastat tree (docs/library.md): it finds the installed
# package and links terrastat::core and the HAL's atomic storage (terrastat::hal_storage),
# nothing else. Build it against an install prefix:
#   cmake --install build/release --prefix /opt/terrastat --component terrastat_dev
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/opt/terrastat
#   cmake --build /tmp/consumer && /tmp/consumer/terrastat_consumer
cmake_minimum_required(VERSION 3.25)
project(terrastat_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(terrastat 0.1 REQUIRED)

add_executable(terrastat_consumer main.cpp)
target_link_libraries(terrastat_consumer PRIVATE terrastat::core terrastat::hal_storage)
