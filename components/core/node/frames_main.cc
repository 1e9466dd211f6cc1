// hx_frames — the one owner of the lab's static frame tree (docs/frames.md).
//
// Reads config/frames.yaml (world_from_platform, effector_from_palm, ...) and
// publishes it, latched, so that the scene service, the lookup service, the
// CLI and any viewer apply the same transforms.
//
// Writes
//   hx/frames/static      FrameTransforms  latched   at start-up; again when a
//                                                    new reader matches (a late
//                                                    joiner's transient-local
//                                                    delivery is not relied on)
//   hx/diagnostics/status ComponentStatus  1 Hz      transforms, readers
//
// A bad file exits at once naming the file, the line and the value.
#include <spdlog/spdlog.h>

#include <string>

#include "hx/core/component.h"
#include "hx/core/config_path.h"
#include "hx/core/frame_messages.h"

namespace {

constexpr int64_t kReaderCheckNs = 200'000'000;

class FramesNode final : public hx::Component {
 public:
  struct Options {
    std::string config_path = hx::default_config_path("frames.yaml");
  };
  struct Config {
    hx::FrameTree tree;
    std::string path;
  };
  static void add_options(hx::CommandLine& app, Options& o) {
    app.add_option("--config", o.config_path, "The lab's static transforms (YAML: transforms: [{parent, child, position, rpy_deg}])")
        ->capture_default_str();
  }
  static Config configure(const Options& o, hx::NodeOptions&) {
    return Config{hx::load_frame_tree_file(o.config_path), o.config_path};
  }

  FramesNode(hx::NodeRuntime& node, const Config& config)
      : Component(node),
        out_(output(hx::topics::kFramesStatic)),
        check_(timer([this](int64_t now_ns) { check_readers(now_ns); })),
        readers_metric_(node.gauge("readers")) {
    hx::to_message(config.tree, message_);
    node.gauge("transforms").set(static_cast<double>(config.tree.transforms().size()));
    for (const hx::FrameLink& t : config.tree.transforms()) {
      const Eigen::Vector3d p = t.parent_from_child.translation();
      const Eigen::Vector3d rpy = hx::rpy_deg(t.parent_from_child.linear());
      spdlog::info("{}_from_{}: position [{:.4f}, {:.4f}, {:.4f}] m, rpy [{:.2f}, {:.2f}, {:.2f}] deg", t.parent,
                   t.child, p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z());
    }
    spdlog::info("frames: {} transforms from {}", config.tree.transforms().size(), config.path);
    out_.write(message_);
    check_.arm(hx::monotonic_ns() + kReaderCheckNs);
  }

 private:
  void check_readers(int64_t now_ns) {
    readers_metric_.set(out_.write_again_for_new_readers(message_));
    check_.arm(now_ns + kReaderCheckNs);
  }

  hx::Output<hx::FrameTransformsPubSubType>& out_;
  hx::Timer& check_;
  hx::Gauge& readers_metric_;
  hx::FrameTransforms message_;
};

}  // namespace

int main(int argc, char** argv) {
  return hx::run_component<FramesNode>(
      argc, argv,
      {"frames",
       "hx_frames: the one owner of the lab's static transforms. Publishes config/frames.yaml\n"
       "(world_from_platform, effector_from_palm, ...) on hx/frames/static, latched, for the\n"
       "scene service, the lookup service, the CLI and viewers (docs/frames.md). Example:\n"
       "  hx_frames --config config/frames.yaml",
       0.0, 0});
}
