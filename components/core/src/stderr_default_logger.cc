// Linked into every test and benchmark binary (cmake/HxHelpers.cmake): the
// default spdlog logger writes to stderr, so that stdout carries only data
// (e.g. `scene_bench --benchmark_format=json` stays valid JSON). The nodes
// set up their own stderr logger (hx::setup_logging).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace {

const bool kStderrDefault = [] {
  spdlog::set_default_logger(spdlog::stderr_color_mt("hx"));
  return true;
}();

}  // namespace
