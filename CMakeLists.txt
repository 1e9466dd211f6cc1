cmake_minimum_required(VERSION 3.25)
project(hx VERSION 0.1.0 LANGUAGES CXX)

# hx — a distributed control system for haptics labs. See README.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# RelWithDebInfo with line tables only (-g1): backtraces and perf keep
# function, file and line, and the build takes about 30 % less time than with
# full -g (a node's main: 40 s -> 25 s, when it still compiled CLI11's header,
# which now only hx_core's command_line.cc and the hx command do). Set the
# variable yourself for full debug info.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG")
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "Flags of RelWithDebInfo builds" FORCE)
endif()

# __FILE__ as the path inside the tree (OpenSSL's and spdlog's macros put it
# into the objects): nothing installed names the source or build tree
# (tests/package_test.sh greps every installed file). Debug information keeps
# its absolute paths, for debuggers in the build tree.
add_compile_options("-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=" "-fmacro-prefix-map=${PROJECT_BINARY_DIR}/=")

# Every executable lands in build/bin, where `hx launch` finds its nodes.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(HX_BUILD_TESTS "Build the unit and integration tests" ON)
option(HX_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
# The FHS layout of `cmake --install` and the packages (cmake/HxInstall.cmake).
include(GNUInstallDirs)
# Installing or packing builds only what is installed (target hx_installed,
# deploy/package), not every test: `cmake --install` never builds.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(HxHelpers)

# Every dependency is a Debian package installed by deploy/install-deps.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS Security: checks of certificates (components/core/src/security.cc)
find_package(Threads REQUIRED)
if(HX_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(HX_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

if(HX_BUILD_TESTS OR HX_BUILD_BENCHMARKS)
  hx_add_stderr_default_logger()
endif()
add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(gateway)
add_subdirectory(deploy)
add_subdirectory(bench)
add_subdirectory(python)
if(HX_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(HxInstall)
