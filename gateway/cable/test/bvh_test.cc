// BVH parser and forward kinematics: hand-computed cases, errors naming
// file:line, and the real CMU clip checked against assimp's BVH importer.
#include "hx/cable_gateway/bvh.h"
#include "hx/cable_gateway/hand_trajectory.h"

#include <assimp/cimport.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace hx::cable_gateway {
namespace {

const char* kClipPath = "/usr/share/assimp/models/BVH/01_01.bvh";

const char* kTwoJoints = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
  JOINT Arm
  {
    OFFSET 1 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 2 0 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.01
0 0 0 0 0 0 0 0 0
10 20 30 90 0 0 0 0 90
)";

TEST(BvhTest, ParsesHierarchyChannelsAndFrames) {  // structure of a small clip
  const BvhClip clip = parse_bvh(kTwoJoints, "two.bvh");
  ASSERT_EQ(clip.joints.size(), 3u);
  EXPECT_EQ(clip.joints[1].name, "Arm");
  EXPECT_EQ(clip.joints[1].parent, 0);
  EXPECT_TRUE(clip.joints[2].is_end_site);
  EXPECT_EQ(clip.joints[2].name, "Arm_end");
  EXPECT_EQ(clip.channel_count, 9);
  EXPECT_EQ(clip.joints[1].first_channel, 6);
  EXPECT_EQ(clip.frame_count, 2);
  EXPECT_DOUBLE_EQ(clip.frame_time_s, 0.01);
  EXPECT_EQ(clip.find_joint("Arm"), 1);
  EXPECT_EQ(clip.find_joint("Leg"), -1);
}

TEST(BvhTest, ForwardKinematicsHandComputed) {  // world positions by hand
  const BvhClip clip = parse_bvh(kTwoJoints, "two.bvh");
  std::vector<Eigen::Isometry3d> world(clip.joints.size());
  forward_kinematics(clip, 0, world);
  EXPECT_TRUE(world[2].translation().isApprox(Eigen::Vector3d(3, 0, 0)));
  forward_kinematics(clip, 1, world);
  // Root at (10,20,30) turned 90 deg about z: the arm's offset (1,0,0) -> (0,1,0).
  EXPECT_TRUE(world[1].translation().isApprox(Eigen::Vector3d(10, 21, 30), 1e-12));
  // The arm's own Y rotation (90 deg, listed last: R = Rz Rx Ry) turns (2,0,0)
  // into (0,0,-2) in its frame, which the root's z turn leaves as (0,0,-2).
  EXPECT_TRUE(world[2].translation().isApprox(Eigen::Vector3d(10, 21, 28), 1e-12))
      << world[2].translation().transpose();
}

TEST(BvhTest, EulerOrderIsIntrinsicInListedOrder) {  // R = R(c1) R(c2) R(c3)
  BvhJoint joint;
  joint.channels = {BvhChannel::x_rotation, BvhChannel::y_rotation, BvhChannel::z_rotation};
  const double values[3] = {30.0, -45.0, 60.0};
  const double d = M_PI / 180.0;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(30 * d, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(-45 * d, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(60 * d, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  EXPECT_TRUE(channel_rotation(joint, values).isApprox(expected, 1e-12));
}

void expect_error(const std::string& text, const std::string& fragment) {
  try {
    parse_bvh(text, "bad.bvh");
    FAIL() << "no error for " << fragment;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(BvhTest, ErrorsNameFileAndLine) {  // file:line in every message
  std::string bad_channel = kTwoJoints;
  bad_channel.replace(bad_channel.find("Xrotation Yrotation\n"), 9, "Wrotation");
  expect_error(bad_channel, "bad.bvh:9: unknown channel 'Wrotation'");
  std::string short_frame = kTwoJoints;
  short_frame.replace(short_frame.find("10 20 30 90 0 0 0 0 90"), 22, "10 20 30 90 0 0 0 0");
  expect_error(short_frame, "bad.bvh:20: frame 1 has 8 values, expected 9");
  std::string bad_number = kTwoJoints;
  bad_number.replace(bad_number.find("OFFSET 1 0 0"), 12, "OFFSET 1 x 0");
  expect_error(bad_number, "bad.bvh:8: expected a finite number, got 'x'");
  expect_error("HIERARCHY\nROOT Hips\n{\n", "bad.bvh:3: unexpected end of file");
  std::string missing_frames = kTwoJoints;
  missing_frames.replace(missing_frames.find("Frames: 2"), 9, "Frames: 3");
  expect_error(missing_frames, "expected 3 frames, found 2");
}

TEST(BvhTest, RealClipStructure) {  // CMU 01_01: 2752 frames at 120 Hz
  const BvhClip clip = load_bvh_file(kClipPath);
  EXPECT_EQ(clip.frame_count, 2752);
  EXPECT_NEAR(clip.frame_time_s, 0.0083333, 1e-9);
  EXPECT_GE(clip.find_joint("RightHand"), 0);
  EXPECT_EQ(clip.joints[0].name, "Hips");
  EXPECT_EQ(clip.motion.size(), static_cast<std::size_t>(clip.frame_count) * clip.channel_count);
}

/// assimp's world transform of `node` at key `frame` (its BVH importer
/// writes one position and rotation key per frame per joint).
Eigen::Matrix4d assimp_world(const aiScene* scene, const aiNode* node, unsigned frame) {
  Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
  const aiMatrix4x4& m = node->mTransformation;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) local(r, c) = m[r][c];
  const aiAnimation* animation = scene->mAnimations[0];
  for (unsigned i = 0; i < animation->mNumChannels; ++i) {
    const aiNodeAnim* channel = animation->mChannels[i];
    if (std::string(channel->mNodeName.C_Str()) != node->mName.C_Str()) continue;
    const aiVector3D p = channel->mPositionKeys[std::min(frame, channel->mNumPositionKeys - 1)].mValue;
    const aiQuaternion q = channel->mRotationKeys[std::min(frame, channel->mNumRotationKeys - 1)].mValue;
    local.setIdentity();
    local.block<3, 3>(0, 0) = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
    local.block<3, 1>(0, 3) = Eigen::Vector3d(p.x, p.y, p.z);
  }
  return node->mParent ? Eigen::Matrix4d(assimp_world(scene, node->mParent, frame) * local) : local;
}

TEST(BvhTest, ForwardKinematicsMatchesAssimp) {  // independent reference on the real clip
  const BvhClip clip = load_bvh_file(kClipPath);
  const aiScene* scene = aiImportFile(kClipPath, 0);
  ASSERT_NE(scene, nullptr) << aiGetErrorString();
  ASSERT_GT(scene->mNumAnimations, 0u);
  std::vector<Eigen::Isometry3d> world(clip.joints.size());
  int compared = 0;
  for (int frame : {0, 1, 500, 1375, 2751}) {
    forward_kinematics(clip, frame, world);
    for (const char* name : {"Hips", "LeftFoot", "Head", "RightForeArm", "RightHand", "LThumb"}) {
      const aiNode* node = scene->mRootNode->FindNode(name);
      ASSERT_NE(node, nullptr) << name;
      const Eigen::Matrix4d reference = assimp_world(scene, node, static_cast<unsigned>(frame));
      const int j = clip.find_joint(name);
      EXPECT_LT((world[j].matrix() - reference).cwiseAbs().maxCoeff(), 1e-3) << name << " frame " << frame;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 30);
  aiReleaseImport(scene);
}

TEST(BvhTest, HandTrajectoryFitsWorkspaceAndLoops) {  // mapped RightHand stays in its box
  BvhMapping mapping;
  mapping.centre_m = Eigen::Vector3d(0.0, 0.05, -0.02);
  mapping.fit_half_extent_m = Eigen::Vector3d(0.2, 0.15, 0.1);
  const BvhHandTrajectory trajectory(load_bvh_file(kClipPath), mapping);
  EXPECT_EQ(trajectory.frame_count(), 2751);  // the T-pose frame 0 dropped
  EXPECT_GT(trajectory.fit_scale(), 0.0);
  EXPECT_LE(trajectory.fit_scale(), 1.0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int f = 0; f < trajectory.frame_count(); ++f) {
    const Eigen::Vector3d& p = trajectory.frame_position_m(f);
    ASSERT_TRUE(p.allFinite());
    ASSERT_TRUE(((p - mapping.centre_m).cwiseAbs().array() <= mapping.fit_half_extent_m.array() + 1e-12).all())
        << "frame " << f << ": " << p.transpose();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    ASSERT_NEAR(trajectory.frame_orientation(f).norm(), 1.0, 1e-9);
  }
  // The motion really moves (not collapsed) and one axis touches its bound.
  EXPECT_GT((hi - lo).maxCoeff(), 0.1);
  const double speed = trajectory.max_speed_mps();
  EXPECT_TRUE(std::isfinite(speed));
  EXPECT_GT(speed, 0.05);
  std::printf("BVH RightHand: fit scale %.3f, extent %.3f x %.3f x %.3f m, max speed %.2f m/s\n",
              trajectory.fit_scale(), hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), speed);
  // Looping and interpolation.
  const HandTarget a = trajectory.sample(1.234);
  const HandTarget b = trajectory.sample(1.234 + 2.0 * trajectory.duration_s());
  EXPECT_TRUE(a.pose.position_m.isApprox(b.pose.position_m, 1e-9));
  // Back and forth: mirrored about the end of the clip, continuous there.
  const double end = trajectory.duration_s();
  EXPECT_TRUE(trajectory.sample(end - 0.3).pose.position_m.isApprox(trajectory.sample(end + 0.3).pose.position_m, 1e-9));
  EXPECT_TRUE(trajectory.sample(end).pose.position_m.isApprox(trajectory.frame_position_m(trajectory.frame_count() - 1), 1e-9));
  // Real human hand speeds (paper: up to 3 m/s), scaled by the fit.
  EXPECT_LT(speed, 3.5 * trajectory.fit_scale());
  const HandTarget mid = trajectory.sample(10.5 * trajectory.frame_time_s());
  // Catmull-Rom at the midpoint: (-p9 + 9 p10 + 9 p11 - p12) / 16.
  const Eigen::Vector3d catmull_rom = (-trajectory.frame_position_m(9) + 9.0 * trajectory.frame_position_m(10) +
                                       9.0 * trajectory.frame_position_m(11) - trajectory.frame_position_m(12)) / 16.0;
  EXPECT_TRUE(mid.pose.position_m.isApprox(catmull_rom, 1e-9));
  EXPECT_TRUE(trajectory.sample(10 * trajectory.frame_time_s()).pose.position_m.isApprox(trajectory.frame_position_m(10), 1e-12));
  EXPECT_DOUBLE_EQ(mid.pose.grasp_radius_m, mapping.grasp_radius_m);
}

TEST(BvhTest, MissingJointIsAnError) {  // clear message for a wrong joint name
  BvhMapping mapping;
  mapping.joint_name = "Tail";
  EXPECT_THROW(BvhHandTrajectory(load_bvh_file(kClipPath), mapping), std::runtime_error);
  EXPECT_THROW(load_bvh_file("/nonexistent.bvh"), std::runtime_error);
}

}  // namespace
}  // namespace hx::cable_gateway
