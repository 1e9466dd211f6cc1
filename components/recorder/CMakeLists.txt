# hx_mcap: MCAP writer and reader (the recorder's storage format), written
# against the MCAP specification (https://mcap.dev/spec). No DDS headers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HX_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(HX_LZ4 REQUIRED IMPORTED_TARGET liblz4)

hx_add_library(hx_mcap
  SOURCES src/mcap_codec.cc src/mcap_writer.cc src/mcap_reader.cc
  PRIVATE_DEPS PkgConfig::HX_ZSTD PkgConfig::HX_LZ4)

hx_add_test(mcap_test SOURCES test/mcap_test.cc DEPS hx_mcap TIMEOUT 300)

hx_add_benchmark(mcap_bench SOURCES bench/mcap_bench.cc DEPS hx_mcap)

# Compatibility with the official TypeScript libraries (@mcap/core,
# @foxglove/omgidl-*): the C++ writer produces a file, tests/mcap_compat/check.mjs
# reads and decodes it. Needs `deploy/install-deps --tests` (npm install in tests/mcap_compat).
if(HX_BUILD_TESTS)
  find_program(NODE node)
  get_filename_component(HX_MCAP_COMPAT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/mcap_compat ABSOLUTE)
  add_executable(mcap_compat_test test/mcap_compat_test.cc)
  target_link_libraries(mcap_compat_test PRIVATE hx_mcap GTest::gtest GTest::gtest_main)
  hx_warnings(mcap_compat_test)
  add_test(NAME mcap_compat_test COMMAND mcap_compat_test)
  set_tests_properties(mcap_compat_test PROPERTIES TIMEOUT 120 LABELS compat
    ENVIRONMENT "HX_NODE=${NODE};HX_MCAP_COMPAT_DIR=${HX_MCAP_COMPAT_DIR};HX_BINARY_DIR=${PROJECT_BINARY_DIR}")
endif()

# hx_recorder_core: the DDS-free recorder logic (samples -> MCAP schemas, channels
# and messages; QoS in channel metadata; per-writer seq gaps) and the replay
# schedule. The node below and `hx replay` wire it to DDS.
# It reads the topic registry (what each output answers: hx/core/topic_registry.h,
# no DDS header) from hx_core.
hx_add_library(hx_recorder_core
  SOURCES src/recording.cc src/replay.cc src/rewrite.cc src/compare.cc src/topic_tables.cc
  DEPS hx_mcap hx_idl_text hx_core_util
  PRIVATE_DEPS hx_core)

hx_add_test(recording_test SOURCES test/recording_test.cc DEPS hx_recorder_core hx_core hx_idl)
hx_add_test(replay_schedule_test SOURCES test/replay_schedule_test.cc DEPS hx_recorder_core)
hx_add_test(compare_test SOURCES test/compare_test.cc DEPS hx_recorder_core hx_idl)
hx_add_benchmark(recorder_bench SOURCES bench/recorder_bench.cc DEPS hx_recorder_core)

# hx_replay: the replay engine of `hx replay` (docs/recording.md): what is
# sent and compared (replay_setup), the player (timed republishing, pause,
# step, seek), the lockstep driver (replay into a component under test), the
# recorded writer's QoS both ways (recorded_qos, also the recorder's), and
# their DDS endpoints and controls. The player and the lockstep driver reach
# DDS only through ReplaySink / ComponentOutputs, so their tests need none.
hx_add_library(hx_replay
  SOURCES src/recorded_qos.cc src/replay_setup.cc src/player.cc src/lockstep.cc src/replay_controls.cc
          src/replay_endpoints.cc
  DEPS hx_recorder_core hx_core)

hx_add_test(recorded_qos_test SOURCES test/recorded_qos_test.cc DEPS hx_replay)
hx_add_test(replay_setup_test SOURCES test/replay_setup_test.cc DEPS hx_replay)
hx_add_test(player_test SOURCES test/player_test.cc DEPS hx_replay)
hx_add_test(lockstep_test SOURCES test/lockstep_test.cc DEPS hx_replay)

# hx_recorder: the node (DDS discovery, raw readers, ComponentStatus).
add_executable(hx_recorder node/recorder_main.cc)
target_link_libraries(hx_recorder PRIVATE hx_replay hx_recorder_core hx_core)
hx_warnings(hx_recorder)

# The machine's timing floor for `hx replay` (bench/replay_timing.sh).
add_executable(replay_timing_floor bench/replay_timing_floor.cc)
target_link_libraries(replay_timing_floor PRIVATE hx_recorder_core hx_core_util)
hx_warnings(replay_timing_floor)
