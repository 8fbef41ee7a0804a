// Without ROS (CBOSTM_WITH_ROS=OFF) the bag component is there and says what is missing.
#include <cbostm/bag/bag_frames.hpp>

#include "error_of.hpp"

#include <gtest/gtest.h>

TEST(BagUnavailable, OpeningABagSaysHowToGetSupport) {
  EXPECT_FALSE(cbostm::bag_support_built());
  const std::string e = cbostm::test::error_of([] { (void)cbostm::BagReader(CBOSTM_SOURCE_DIR "/CMakeLists.txt"); });
  EXPECT_NE(e.find("built without rosbag support"), std::string::npos) << e;
}
