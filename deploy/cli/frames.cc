// hx frames: the lab's frame tree as hx_frames publishes it on
// hx/frames/static (docs/frames.md), and where a point lands in another frame.
//
//   hx frames                                  every transform, and world_from_X of each frame
//   hx frames --point 0 0 -0.19 --from platform --to world
//   hx frames --config config/frames.yaml      the file, without DDS (the same tree)
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "hx/core/clock.h"
#include "hx/core/frame_messages.h"
#include "hx/core/stop.h"
#include "hx/core/topic_io.h"
#include "hx/core/topics.h"

namespace hx::cli {

namespace {

struct FramesOptions {
  DomainOptions domain;
  double timeout_s = 3.0;
  std::string config;
  std::vector<double> point;
  std::string from = frames::platform({});  // platform_a
  std::string to = frames::kWorld;
  bool json = false;
};

std::string pose_text(const Eigen::Isometry3d& t, bool json) {
  const Eigen::Vector3d p = t.translation();
  const Eigen::Vector3d rpy = rpy_deg(t.linear());
  const Eigen::Quaterniond q(t.linear());
  char buf[256];
  if (json)
    std::snprintf(buf, sizeof(buf),
                  "{\"position\":[%.9g,%.9g,%.9g],\"orientation\":{\"w\":%.9g,\"x\":%.9g,\"y\":%.9g,\"z\":%.9g}}", p.x(),
                  p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
  else
    std::snprintf(buf, sizeof(buf), "position [%.4f, %.4f, %.4f] m  rpy [%.2f, %.2f, %.2f] deg", p.x(), p.y(), p.z(),
                  rpy.x(), rpy.y(), rpy.z());
  return buf;
}

/// The tree from the file, or the newest hx/frames/static within the timeout.
bool read_tree(const FramesOptions& o, FrameTree& tree, std::string& source) {
  if (!o.config.empty()) {
    tree = load_frame_tree_file(o.config);
    source = o.config;
    return true;
  }
  Participant participant(o.domain.participant("hx_frames_cli"));
  Wakeup wakeup;
  Reader<hx::FrameTransformsPubSubType> reader(participant, std::string(topics::kFramesStatic.name),
                                               std::string(topics::kFramesStatic.qos_profile), &wakeup);
  hx::FrameTransforms message;
  bool got = false;
  const int64_t end = monotonic_ns() + static_cast<int64_t>(o.timeout_s * 1e9);
  while (monotonic_ns() < end && !stop_flag().load() && !got) {
    wakeup.wait_for(std::chrono::milliseconds(50));
    while (reader.take_next(message)) got = true;
  }
  if (!got) return false;
  tree = from_message(message);
  source = std::string(topics::kFramesStatic.name) + " from " + message.header().source().to_string();
  return true;
}

int run_frames(const FramesOptions& o) {
  FrameTree tree;
  std::string source;
  if (!read_tree(o, tree, source)) {
    std::cerr << "hx frames: no " << topics::kFramesStatic.name << " on domain " << o.domain.domain_id << " within "
              << o.timeout_s << " s (is hx_frames running? deploy/run-lab starts it; or read the file: --config "
              << "config/frames.yaml)\n";
    return 1;
  }
  if (!o.point.empty()) {
    const auto t = tree.find(o.to, o.from);
    if (!t) {
      std::cerr << "hx frames: '" << o.from << "' and '" << o.to << "' are not connected in " << source
                << " (frames: ";
      for (const std::string& f : tree.frames()) std::cerr << f << " ";
      std::cerr << ")\n";
      return 1;
    }
    const Eigen::Vector3d p = *t * Eigen::Vector3d(o.point[0], o.point[1], o.point[2]);
    if (o.json)
      std::printf("{\"from\":\"%s\",\"to\":\"%s\",\"point\":[%.9g,%.9g,%.9g]}\n", o.from.c_str(), o.to.c_str(), p.x(),
                  p.y(), p.z());
    else
      std::printf("[%.6f, %.6f, %.6f] in %s = [%.6f, %.6f, %.6f] in %s\n", o.point[0], o.point[1], o.point[2],
                  o.from.c_str(), p.x(), p.y(), p.z(), o.to.c_str());
    return 0;
  }
  if (o.json) {
    std::printf("{\"source\":\"%s\",\"transforms\":[", source.c_str());
    for (std::size_t i = 0; i < tree.transforms().size(); ++i) {
      const FrameLink& t = tree.transforms()[i];
      std::printf("%s{\"parent\":\"%s\",\"child\":\"%s\",\"parent_from_child\":%s}", i ? "," : "", t.parent.c_str(),
                  t.child.c_str(), pose_text(t.parent_from_child, true).c_str());
    }
    std::printf("]}\n");
    return 0;
  }
  std::printf("%s: %zu transforms\n", source.c_str(), tree.transforms().size());
  for (const FrameLink& t : tree.transforms())
    std::printf("  %-40s %s\n", (t.parent + "_from_" + t.child).c_str(), pose_text(t.parent_from_child, false).c_str());
  std::printf("frames:");
  for (const std::string& f : tree.frames()) std::printf(" %s", f.c_str());
  std::printf("\n");
  std::printf("moving: platform_<p>_from_effector_<p> (hx/cable/<p>/effector, platform p's forward kinematics)\n");
  return 0;
}

}  // namespace

void add_frames_command(CLI::App& app) {
  auto o = std::make_shared<FramesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "frames", "Show the lab's frame tree (hx/frames/static from hx_frames), or map a point between two frames");
  add_domain_options(*cmd, o->domain);
  cmd->add_option("--timeout", o->timeout_s, "Seconds to wait for hx/frames/static")->capture_default_str();
  cmd->add_option("--config", o->config, "Read this frames file (config/frames.yaml) instead of the topic");
  cmd->add_option("--point", o->point, "A point X Y Z (m) in --from to print in --to")->expected(3);
  cmd->add_option("--from", o->from, "The frame --point is given in")->capture_default_str();
  cmd->add_option("--to", o->to, "The frame to print --point in")->capture_default_str();
  cmd->add_flag("--json", o->json, "JSON instead of text");
  cmd->callback([o] {
    try {
      exit_code() = run_frames(*o);
    } catch (const std::exception& e) {
      std::cerr << "hx frames: " << e.what() << "\n";
      exit_code() = 1;
    }
  });
}

}  // namespace hx::cli
