// resume_file: a snapshot read back is the snapshot written (17 digits), an
// absent file is no error, a malformed one names its line.
#include "hx/world/resume_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace hx::world {
namespace {

TEST(ResumeFile, ASnapshotReadBackIsTheOneWritten) {
  const std::string path = (std::filesystem::temp_directory_path() / "hx_resume_file_test.txt").string();
  WorldSnapshot out;
  out.step = 123456;
  out.names = {"box", "crate"};
  ObjectState a;
  a.position_m = {0.1f, -0.25f, 1.0 / 3.0};
  a.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  a.linear_velocity_mps = {1e-9, 2.5, -3.0};
  a.angular_velocity_radps = {0.0, 0.0, 7.0 / 9.0};
  out.states = {a, ObjectState{}};
  ASSERT_TRUE(write_resume_file(path, out));
  WorldSnapshot in;
  bool found = false;
  EXPECT_EQ(read_resume_file(path, in, found), "");
  EXPECT_TRUE(found);
  EXPECT_EQ(in.step, out.step);
  EXPECT_EQ(in.names, out.names);
  ASSERT_EQ(in.states.size(), 2u);
  EXPECT_EQ(in.states[0].position_m, a.position_m);
  EXPECT_EQ(in.states[0].orientation.coeffs(), a.orientation.coeffs());
  EXPECT_EQ(in.states[0].angular_velocity_radps, a.angular_velocity_radps);
  EXPECT_EQ(read_resume_file(path + ".absent", in, found), "");
  EXPECT_FALSE(found);
  std::ofstream(path) << "hx_world_resume 1\nstep 5\nobjects 1\nbox 1 2 3\n";
  EXPECT_NE(read_resume_file(path, in, found).find("line 4: expected 13 numbers after 'box'"), std::string::npos);
}

}  // namespace
}  // namespace hx::world
