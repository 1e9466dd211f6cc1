# An out-of-tree cable driver plugin (docs/drivers.md): built against an
# installed hx (the hx-dev package, or `cmake --install` of hx to a prefix):
#
#   cmake -S examples/cable_driver -B build-driver [-DCMAKE_PREFIX_PATH=/opt/hx]
#   cmake --build build-driver
#
# It makes libexample_units.so; name it in a cable gateway file:
#   gateway: {driver: {plugin: /path/to/libexample_units.so}}
# or copy it to <prefix>/lib/hx/drivers and name it without a directory.
cmake_minimum_required(VERSION 3.25)
project(hx_example_cable_driver LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hx CONFIG REQUIRED)

add_library(example_units MODULE example_units.cc)
target_link_libraries(example_units PRIVATE hx::cable_gateway)
# The plugin exports its entry point only; the static hx libraries it links
# stay its own (docs/drivers.md, "Linking").
set_target_properties(example_units PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(example_units PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
