# hx_core_util: configuration, logging, loops and statistics. No DDS: the
# pure algorithm libraries may link it.
hx_add_library(hx_core_util
  SOURCES src/config.cc
  DEPS yaml-cpp spdlog::spdlog Threads::Threads)

hx_add_test(config_test SOURCES test/config_test.cc DEPS hx_core_util)
