// lookup_table_test: the sampled curves reproduce F, carry their attributes,
// mirror exactly for the left hand, and the version tracks model and options.
#include "hx/lookup/lookup_table.h"

#include "hx/hand/forward_kinematics.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <random>

namespace hx::lookup {
namespace {

hand::HandModel load_right() { return hand::load_hand_model_file(hx_source_path("config/hand/right.yaml")); }

TEST(LookupTable, DefaultIs128SamplesWithBendAttribute) {
  const hand::HandModel model = load_right();
  const LookupTables tables = build_lookup_tables(model);
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const FingerCurve& c = tables.fingers[static_cast<std::size_t>(f)];
    ASSERT_EQ(c.vertex_count(), 128);
    EXPECT_EQ(c.attribute_count, 1);
    EXPECT_EQ(c.attribute_names[0], "bend");
    EXPECT_EQ(c.bend(0), 0.0);
    EXPECT_EQ(c.bend(127), 1.0);
    EXPECT_DOUBLE_EQ(c.bend(10), 10.0 / 127.0);
    // Vertex 0 is the extended finger: |tip − MCP| = finger length.
    EXPECT_NEAR(c.points_curve[0].norm(), model.finger_length_m(f), 1e-12);
  }
}

TEST(LookupTable, PlacedCurvesReproduceTheForwardModel) {
  const hand::HandModel model = load_right();
  const LookupTables tables = build_lookup_tables(model);
  hand::HandData data(model);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> vertex(0, 127);
  std::array<Eigen::Isometry3d, hand::kFingerCount> frames;
  for (int trial = 0; trial < 100; ++trial) {
    hand::GloveParameters glove;
    for (int f = 0; f < hand::kFingerCount; ++f) glove.abduction[static_cast<std::size_t>(f)] = u(rng);
    glove.thumb_cmc_flex = u(rng);
    Eigen::Isometry3d world_from_wrist = Eigen::Isometry3d::Identity();
    world_from_wrist.linear() = Eigen::Quaterniond(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)
                                    .normalized().toRotationMatrix();
    world_from_wrist.translation() << u(rng), u(rng), u(rng);
    const int v = vertex(rng);
    glove.bend.fill(tables.fingers[0].bend(v));
    hand::place_curves(model, world_from_wrist, glove, frames);
    hand::forward_kinematics(model, world_from_wrist, glove, data);
    for (int f = 0; f < hand::kFingerCount; ++f) {
      const auto fs = static_cast<std::size_t>(f);
      EXPECT_NEAR((frames[fs] * tables.fingers[fs].points_curve[static_cast<std::size_t>(v)] -
                   data.fingertip_world[fs]).norm(), 0.0, 1e-12);
    }
  }
}

TEST(LookupTable, JointAngleAttributesAreOptional) {
  const hand::HandModel model = load_right();
  LookupOptions options;
  options.samples = 16;
  options.joint_angle_attributes = true;
  const LookupTables tables = build_lookup_tables(model, options);
  const FingerCurve& index = tables.fingers[hand::kIndex];
  ASSERT_EQ(index.attribute_count, 4);  // bend, mcp, pip, dip
  EXPECT_EQ(index.attribute_names[2], "pip_flex_rad");
  EXPECT_NEAR(index.attribute(15, 2), 100.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(tables.fingers[hand::kThumb].attribute_count, 3);  // bend, mcp, ip
}

TEST(LookupTable, LeftTablesAreRightTablesMirroredInX) {
  const hand::HandModel right = load_right();
  const LookupTables r = build_lookup_tables(right);
  const LookupTables l = build_lookup_tables(hand::mirrored(right));
  EXPECT_EQ(l.side, hand::Side::left);
  for (int f = 0; f < hand::kFingerCount; ++f) {
    const auto fs = static_cast<std::size_t>(f);
    ASSERT_EQ(l.fingers[fs].vertex_count(), r.fingers[fs].vertex_count());
    for (int v = 0; v < r.fingers[fs].vertex_count(); ++v) {
      const Eigen::Vector3d& pr = r.fingers[fs].points_curve[static_cast<std::size_t>(v)];
      const Eigen::Vector3d& pl = l.fingers[fs].points_curve[static_cast<std::size_t>(v)];
      EXPECT_EQ(pl.x(), -pr.x());
      EXPECT_EQ(pl.y(), pr.y());
      EXPECT_EQ(pl.z(), pr.z());
    }
    EXPECT_EQ(l.fingers[fs].attributes, r.fingers[fs].attributes);
  }
}

TEST(LookupTable, VersionChangesWithModelAndOptions) {
  const hand::HandModel model = load_right();
  LookupTables tables = build_lookup_tables(model);
  EXPECT_EQ(tables.version, lookup_version(model, LookupOptions{}));
  EXPECT_FALSE(rebuild_if_changed(model, LookupOptions{}, tables));
  LookupOptions more;
  more.samples = 256;
  EXPECT_NE(lookup_version(model, more), tables.version);
  EXPECT_NE(lookup_version(hand::mirrored(model), LookupOptions{}), tables.version);
  std::array<hand::FingerModel, hand::kFingerCount> fingers;
  for (int f = 0; f < hand::kFingerCount; ++f) fingers[static_cast<std::size_t>(f)] = model.finger(f);
  fingers[hand::kLittle].joints[3].angle_at_bend1_rad += 1e-6;
  const hand::HandModel changed(hand::Side::right, model.hand_length_m(), fingers);
  EXPECT_TRUE(rebuild_if_changed(changed, LookupOptions{}, tables));
  EXPECT_EQ(tables.model_hash, changed.hash());
  EXPECT_FALSE(rebuild_if_changed(changed, LookupOptions{}, tables));
  EXPECT_TRUE(rebuild_if_changed(changed, more, tables));
  EXPECT_EQ(tables.fingers[0].vertex_count(), 256);
}

TEST(LookupTable, RejectsFewerThanTwoSamples) {
  LookupOptions options;
  options.samples = 1;
  EXPECT_THROW(build_lookup_tables(load_right(), options), std::invalid_argument);
}

}  // namespace
}  // namespace hx::lookup
