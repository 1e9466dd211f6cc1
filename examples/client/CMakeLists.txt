# A third-party client of an hx lab, built against an installed hx-dev only:
#   cmake -S examples/client -B client-build && cmake --build client-build
# (with hx installed at another prefix: -DCMAKE_PREFIX_PATH=<prefix>).
cmake_minimum_required(VERSION 3.16)
project(hx_client_example LANGUAGES CXX)

find_package(hx CONFIG REQUIRED)

add_executable(hx_client_example client.cc)
target_compile_features(hx_client_example PRIVATE cxx_std_17)
target_link_libraries(hx_client_example PRIVATE hx::core)
