# Fuzz targets (issue 11): one per input that comes from outside.
#
#   target               what it feeds                         links
#   cdr_decoder          hx echo/info's IDL-driven CDR decoder  hx_idl_text
#   mcap_reader          hx info/replay's MCAP reader           hx_recorder_core
#   platform_yaml        config/cable/platform.yaml loader      hx_tension
#   cable_gateway_yaml   config/cable/gateway.yaml (+ platform) hx_cable_gateway
#   glove_gateway_yaml   config/glove/sim.yaml                  hx_dexmo_gateway
#   lookup_yaml          config/glove/lookup.yaml + hand model  hx_lookup
#   scene_yaml           config/scenes/*.yaml (load_scene)      hx_scene
#   scene_service_yaml   config/scenes/service.yaml             hx_scene
#   deployment_yaml      config/deploy/*.yaml (hx launch)       hx_launch
#   mesh_import          assimp import of a scene mesh          hx_scene
#   cable_command        hx/cable/a/command -> CableGateway -> loop hx_cable_messages
#   glove_command        hx/glove/right/command -> command safety     hx_glove_messages
#   wrench_request       hx/cable/a/wrench_request -> tensions    hx_tension_messages, hx_cable_messages
#
# Normal build (gcc): each fuzz_<target> is linked with replay_main.cc and a
# ctest fuzz_<target> (LABELS fuzz) replays tests/fuzz/corpus/<target> and
# tests/fuzz/regressions/<target> (every crash found, kept as a regression).
#
# -DHX_FUZZ=ON (clang; bench/fuzz.sh): the same targets are real libFuzzer
# binaries (-fsanitize=fuzzer,address,undefined). The hx libraries they link
# are instrumented through CMAKE_CXX_FLAGS, which bench/fuzz.sh sets to
# "-fsanitize=address,undefined -fno-sanitize-recover=undefined
# -fsanitize=fuzzer-no-link" for the whole build-fuzz tree.
option(HX_FUZZ "Build the fuzz targets as libFuzzer binaries (clang; see bench/fuzz.sh)" OFF)

set(HX_FUZZ_TARGETS
  cdr_decoder mcap_reader
  platform_yaml cable_gateway_yaml glove_gateway_yaml lookup_yaml scene_yaml scene_service_yaml deployment_yaml
  mesh_import
  cable_command glove_command wrench_request)
set(HX_FUZZ_DEPS_cdr_decoder hx_idl_text)
set(HX_FUZZ_DEPS_mcap_reader hx_recorder_core)
set(HX_FUZZ_DEPS_platform_yaml hx_tension)
set(HX_FUZZ_DEPS_cable_gateway_yaml hx_cable_gateway)
set(HX_FUZZ_DEPS_glove_gateway_yaml hx_dexmo_gateway)
set(HX_FUZZ_DEPS_lookup_yaml hx_lookup)
set(HX_FUZZ_DEPS_scene_yaml hx_scene)
set(HX_FUZZ_DEPS_scene_service_yaml hx_scene)
set(HX_FUZZ_DEPS_deployment_yaml hx_launch)
set(HX_FUZZ_DEPS_mesh_import hx_scene)
set(HX_FUZZ_DEPS_cable_command hx_cable_messages)
set(HX_FUZZ_DEPS_glove_command hx_glove_messages)
set(HX_FUZZ_DEPS_wrench_request hx_tension_messages hx_cable_messages)

if(HX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HX_FUZZ=ON needs clang (libFuzzer): configure with CMAKE_CXX_COMPILER=clang++-14 (bench/fuzz.sh)")
  endif()
  if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(WARNING "HX_FUZZ=ON without -fsanitize=fuzzer-no-link in CMAKE_CXX_FLAGS: the hx libraries are not "
                    "instrumented (no coverage, no sanitizers inside them); bench/fuzz.sh sets it")
  endif()
endif()

# The repository (config/ files the harnesses read), also when this
# directory is added from a wrapper project (bench/fuzz.sh).
get_filename_component(HX_FUZZ_REPOSITORY ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

set(HX_FUZZ_ALL "")
if(NOT HX_FUZZ)
  # The replay main, compiled once for every target (an object library).
  add_library(hx_fuzz_replay_main OBJECT replay_main.cc)
  target_compile_features(hx_fuzz_replay_main PRIVATE cxx_std_17)
  hx_warnings(hx_fuzz_replay_main)
endif()
foreach(target ${HX_FUZZ_TARGETS})
  # Targets whose component is left out of the build (HX_SKIP_COMPONENTS) are skipped.
  set(missing FALSE)
  foreach(dep ${HX_FUZZ_DEPS_${target}})
    if(dep MATCHES "^hx_" AND NOT TARGET ${dep})
      set(missing TRUE)
    endif()
  endforeach()
  if(missing)
    continue()
  endif()
  set(name fuzz_${target})
  if(HX_FUZZ)
    add_executable(${name} fuzz_${target}.cc)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    add_executable(${name} fuzz_${target}.cc)
    target_link_libraries(${name} PRIVATE hx_fuzz_replay_main)
  endif()
  target_link_libraries(${name} PRIVATE ${HX_FUZZ_DEPS_${target}})
  target_compile_features(${name} PRIVATE cxx_std_17)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HX_FUZZ_SOURCE_DIR="${HX_FUZZ_REPOSITORY}")
  hx_warnings(${name})
  list(APPEND HX_FUZZ_ALL ${name})

  # The replay of the checked-in inputs (seconds). Under HX_FUZZ the libFuzzer
  # binary replays them too (-runs=0 only executes the given corpus).
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  if(HX_FUZZ)
    set(flags -runs=0)
    if(target STREQUAL "mesh_import")
      list(APPEND flags -detect_leaks=0)  # assimp's own leaks (docs/reliability.md)
    endif()
    add_test(NAME ${name} COMMAND ${name} ${flags} ${dirs})
  else()
    add_test(NAME ${name} COMMAND ${name} ${dirs})
  endif()
  set(environment "HX_SOURCE_DIR=${HX_FUZZ_REPOSITORY}")
  if(HX_FUZZ AND target STREQUAL "mesh_import")
    list(APPEND environment "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 120 ENVIRONMENT "${environment}")
endforeach()

# All fuzz targets at once: cmake --build build --target hx_fuzz_targets
add_custom_target(hx_fuzz_targets DEPENDS ${HX_FUZZ_ALL})
