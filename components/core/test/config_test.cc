// Checks that configuration errors name the file, the line, the key and the value.
#include "hx/core/config.h"

#include <gtest/gtest.h>

#include <functional>

namespace hx {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, BadNumberNamesFileLineKeyAndValue) {
  const ConfigNode root = parse_config("frame:\n  a: 0.3\n  b: wide\n", "cable.yaml");
  EXPECT_EQ(error_of([&] { root.child("frame").get<double>("b"); }),
            "cable.yaml:3: frame.b: expected a number, got 'wide'");
}

TEST(Config, MissingKeyNamesParentLine) {
  const ConfigNode root = parse_config("x: 1\nframe:\n  a: 0.3\n", "cable.yaml");
  EXPECT_EQ(error_of([&] { root.child("frame").get<double>("c"); }),
            "cable.yaml:3: frame: missing required key 'c'");
}

TEST(Config, OutOfRangeAndNonFiniteAreRejected) {
  const ConfigNode root = parse_config("t_min: -2\nt_max: .nan\n", "limits.yaml");
  EXPECT_EQ(error_of([&] { root.get_in_range<double>("t_min", 0.0, 10.0); }),
            "limits.yaml:1: t_min: value -2 is out of range [0, 10]");
  EXPECT_EQ(error_of([&] { root.get_in_range<double>("t_max", 0.0, 10.0); }),
            "limits.yaml:2: t_max: expected a finite number, got '.nan'");
}

TEST(Config, UnknownKeyIsNamed) {
  const ConfigNode root = parse_config("rate_hz: 30\nrtae_hz: 40\n", "node.yaml");
  EXPECT_EQ(error_of([&] { root.expect_only_keys({"rate_hz"}); }),
            "node.yaml:2: rtae_hz: unknown key 'rtae_hz' (allowed: rate_hz)");
}

TEST(Config, SyntaxErrorNamesLine) {
  EXPECT_EQ(error_of([&] { parse_config("a: 1\nb: [1, 2\n", "broken.yaml"); }).rfind("broken.yaml:", 0), 0u);
}

TEST(Config, MissingFileIsNamed) {
  EXPECT_EQ(error_of([&] { load_config("/nonexistent/hx.yaml"); }),
            "/nonexistent/hx.yaml: cannot open configuration file");
}

TEST(Config, VectorsAndDefaults) {
  const ConfigNode root = parse_config("p: [1, 2, 3]\n", "v.yaml");
  EXPECT_EQ(root.get_vector("p", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(root.get_or<int>("samples", 128), 128);
  EXPECT_EQ(error_of([&] { root.get_vector("p", 2); }), "v.yaml:1: p: expected 2 numbers, got 3");
}

}  // namespace
TEST(Config, PathsResolveRelativeToTheConfigFilesDirectory) {
  EXPECT_EQ(hx::resolve_relative_to("config/cable/gateway.yaml", "platform.yaml"), "config/cable/platform.yaml");
  EXPECT_EQ(hx::resolve_relative_to("config/scenes/service.yaml", "../hand/right.yaml"),
            "config/scenes/../hand/right.yaml");
  EXPECT_EQ(hx::resolve_relative_to("/etc/hx/lab.yaml", "nodes"), "/etc/hx/nodes");
  EXPECT_EQ(hx::resolve_relative_to("lab.yaml", "nodes"), "nodes");  // the file's directory is the current one
  EXPECT_EQ(hx::resolve_relative_to("config/lab.yaml", "/abs/x.bvh"), "/abs/x.bvh");
  EXPECT_EQ(hx::resolve_relative_to("config/lab.yaml", ""), "");
  EXPECT_EQ(hx::resolve_relative_to("/lab.yaml", "x"), "/x");
}

}  // namespace hx
