# Deployment and lab files (config/deploy): the loader, the supervisor's
# restart policy and the per-host DDS profiles, with no DDS header (hx_core
# for the device names' rule, hx/core/topic_registry.h).
hx_add_library(hx_launch SOURCES launch/src/deployment.cc launch/src/restart.cc launch/src/lab_profiles.cc
               DEPS hx_core_util hx_core tinyxml2::tinyxml2)
target_include_directories(hx_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/launch/include)

# The hx command (deploy/cli) and the deployment files (config/deploy).
add_executable(hx cli/main.cc cli/scan.cc cli/topics.cc cli/echo.cc cli/status.cc cli/frames.cc cli/launch.cc cli/deploy.cc
                  cli/record.cc cli/bridge.cc cli/info.cc cli/export.cc cli/replay.cc cli/rewrite.cc cli/security.cc cli/cli_support.cc)
target_link_libraries(hx PRIVATE hx_core hx_idl_text hx_recorder_core hx_replay hx_launch CLI11::CLI11)
# `hx record` runs the recorder node (components/recorder) found next to hx.
add_dependencies(hx hx_recorder)
# `hx bridge` runs the bridge node (components/bridge) found next to hx.
if(TARGET hx_bridge)
  add_dependencies(hx hx_bridge)
endif()
hx_warnings(hx)
# A unity build: the subcommands are compiled 8 to a translation unit. Each
# includes CLI11 (header-only) and the DDS headers, which cost more than the
# subcommand's own code (docs/performance.md, "The build").
set_target_properties(hx PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)

# Demo, test and benchmark nodes.
add_executable(hx_probe probe/hx_probe.cc)
target_link_libraries(hx_probe PRIVATE hx_core CLI11::CLI11)
hx_warnings(hx_probe)

hx_add_test(restart_test SOURCES launch/test/restart_test.cc DEPS hx_launch)
hx_add_test(lab_test SOURCES launch/test/lab_test.cc DEPS hx_launch fastrtps)
