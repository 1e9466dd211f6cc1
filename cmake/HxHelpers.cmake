# Small helpers shared by every component's CMakeLists.txt.

# Warnings for hx's own code (never for generated code).
function(hx_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()

# hx_add_library(NAME SOURCES a.cc b.cc DEPS lib1 lib2)
# Defines the library target NAME with include/ as its public include dir.
function(hx_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  hx_warnings(${name})
endfunction()

# Every test and benchmark binary links hx_stderr_default_logger (the
# default spdlog logger on stderr: components/core/src/stderr_default_logger.cc),
# an object library compiled once, not once per binary (it was 69 of the
# build's 240 compilations).
function(hx_add_stderr_default_logger)
  add_library(hx_stderr_default_logger OBJECT ${PROJECT_SOURCE_DIR}/components/core/src/stderr_default_logger.cc)
  target_link_libraries(hx_stderr_default_logger PRIVATE spdlog::spdlog)
endfunction()

# hx_add_test(NAME SOURCES a_test.cc DEPS lib [LABELS unit] [TIMEOUT s])
# A GoogleTest executable registered with ctest (one ctest entry per binary,
# so that each test target runs in one process).
function(hx_add_test name)
  if(NOT HX_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main spdlog::spdlog hx_stderr_default_logger)
  hx_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}"
    ENVIRONMENT "HX_SOURCE_DIR=${PROJECT_SOURCE_DIR};HX_BINARY_DIR=${PROJECT_BINARY_DIR};FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml")
endfunction()

# hx_add_benchmark(NAME SOURCES a_bench.cc DEPS lib)
# A Google Benchmark executable. Each is also registered with ctest under the
# label "bench" with a short minimum time, so that CI proves it runs.
function(hx_add_benchmark name)
  if(NOT HX_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;ARGS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark spdlog::spdlog hx_stderr_default_logger)
  hx_warnings(${name})
  if(HX_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.01 ${ARG_ARGS})
    set_tests_properties(${name}_smoke PROPERTIES TIMEOUT 300 LABELS bench
      ENVIRONMENT "HX_SOURCE_DIR=${PROJECT_SOURCE_DIR};HX_BINARY_DIR=${PROJECT_BINARY_DIR};FASTRTPS_DEFAULT_PROFILES_FILE=${PROJECT_SOURCE_DIR}/config/dds/hx_profiles.xml")
  endif()
endfunction()
