# hx_core_util: configuration, logging, clocks, loops, statistics and stop
# signals. No DDS: the pure algorithm libraries may link it.
hx_add_library(hx_core_util
  SOURCES src/config.cc src/histogram.cc src/loop.cc src/stop.cc src/logging.cc src/device.cc src/frames.cc src/metrics.cc
      src/config_path.cc src/security_domains.cc
  DEPS yaml-cpp spdlog::spdlog Threads::Threads Eigen3::Eigen)
# No build-time path: the configuration is found relative to the executable
# (hx/core/config_path.h; the build tree's share/hx links: cmake/HxInstall.cmake).

# hx_core: the DDS runtime of every node (participant from config/dds, typed
# and raw endpoints, ComponentStatus at 1 Hz, command-line options).
# CLI11 is private: the nodes declare their options through hx::CommandLine
# (hx/core/command_line.h), so that its header is compiled here, not in each
# node; a program that uses CLI::App itself (the hx command) links CLI11::CLI11.
hx_add_library(hx_core
  SOURCES src/participant.cc src/domain.cc src/raw.cc src/observer.cc src/node.cc src/topics.cc src/component.cc src/security.cc
          src/gateway_core.cc src/command_line.cc
  DEPS hx_core_util hx_idl fastrtps fastcdr tinyxml2::tinyxml2 Eigen3::Eigen OpenSSL::Crypto
  PRIVATE_DEPS CLI11::CLI11)

hx_add_test(config_test SOURCES test/config_test.cc DEPS hx_core_util)
hx_add_test(config_path_test SOURCES test/config_path_test.cc DEPS hx_core_util)
hx_add_test(loop_test SOURCES test/loop_test.cc DEPS hx_core_util)
hx_add_test(deadline_watch_test SOURCES test/deadline_watch_test.cc DEPS hx_core_util)
hx_add_test(metrics_test SOURCES test/metrics_test.cc DEPS hx_core_util)
hx_add_test(frames_tree_test SOURCES test/frames_tree_test.cc DEPS hx_core_util)
hx_add_test(participant_test SOURCES test/participant_test.cc DEPS hx_core)
hx_add_test(component_test SOURCES test/component_test.cc DEPS hx_core)
hx_add_test(gateway_core_test SOURCES test/gateway_core_test.cc DEPS hx_core)
hx_add_test(domain_test SOURCES test/domain_test.cc DEPS hx_core CLI11::CLI11)
hx_add_test(observer_test SOURCES test/observer_test.cc DEPS hx_core)
hx_add_test(security_roles_test SOURCES test/security_roles_test.cc DEPS hx_core)
hx_add_test(security_domains_test SOURCES test/security_domains_test.cc DEPS hx_core)

# hx_frames: the one owner of the lab's static transforms (hx/frames/static).
add_executable(hx_frames node/frames_main.cc)
target_link_libraries(hx_frames PRIVATE hx_core)
hx_warnings(hx_frames)
