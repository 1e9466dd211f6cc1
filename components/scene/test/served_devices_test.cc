// The scene service's device lists (hx/scene/served_devices.h): --gloves
// and --platforms, and the names of each instance's figures.
#include "hx/scene/served_devices.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace hx::scene {
namespace {

using Names = std::vector<std::string>;

// A list is read in its order; one name is a list.
TEST(ServedDevices, AListGivesItsNamesInOrder) {
  EXPECT_EQ(parse_device_list("--gloves", "right"), (Names{"right"}));
  EXPECT_EQ(parse_device_list("--gloves", "right,left"), (Names{"right", "left"}));
  EXPECT_EQ(parse_device_list("--platforms", "b,a,c_2"), (Names{"b", "a", "c_2"}));
  EXPECT_EQ(device_list_error("right,left"), "");
}

// Every bad list says which value is wrong and why.
TEST(ServedDevices, NoneNamesNoDevice) {  // --platforms none: the platform's environment is another node
  EXPECT_EQ(device_list_error("none"), "");
  EXPECT_TRUE(parse_device_list("--platforms", "none").empty());
  EXPECT_NE(device_list_error("none,a"), "") << "none is not a device name in a list";
}

TEST(ServedDevices, ABadListNamesTheBadValue) {
  EXPECT_NE(device_list_error("").find("empty list"), std::string::npos);
  EXPECT_EQ(device_list_error("right,Left"), "'Left' in 'right,Left': a device name starts with a lower-case letter");
  EXPECT_EQ(device_list_error("right,,left"), "'' in 'right,,left': a device name cannot be empty");
  EXPECT_EQ(device_list_error("right,"), "'' in 'right,': a device name cannot be empty");
  EXPECT_EQ(device_list_error("right, left"), "' left' in 'right, left': a device name starts with a lower-case letter");
  EXPECT_EQ(device_list_error("a-b"), "'a-b' in 'a-b': a device name has only a-z, 0-9 and _ (not '-')");
  EXPECT_EQ(device_list_error("left,right,left"), "'left' is named twice in 'left,right,left'");
}

// parse_device_list throws the error with the option's name in front.
TEST(ServedDevices, ParsingABadListThrowsNamingTheOption) {
  try {
    parse_device_list("--platforms", "a,B");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--platforms: 'B' in 'a,B': a device name starts with a lower-case letter");
  }
}

// The default instance keeps the figure's name; every other has its name appended.
TEST(ServedDevices, OnlyOtherInstancesSuffixTheirFigures) {
  EXPECT_EQ(instance_figure("curve_query", "right", "right"), "curve_query");
  EXPECT_EQ(instance_figure("curve_query", "left", "right"), "curve_query_left");
  EXPECT_EQ(instance_figure("haptics", "b", "a"), "haptics_b");
}

}  // namespace
}  // namespace hx::scene
