// cloud_to_frame on clouds without points: an empty frame, at once, whatever the other dimension
// claims (fuzz_bag_messages: 0 x 2,000,000,000 walked two billion empty rows).
#include <cbostm/bag/message_frames.hpp>

#include <gtest/gtest.h>

#include <chrono>

namespace cbostm::test {
namespace {

bag::CloudMessage xyz_cloud(std::uint32_t width, std::uint32_t height) {
  bag::CloudMessage cloud;
  cloud.width = width;
  cloud.height = height;
  cloud.fields = {{"x", 0, bag::PointFieldType::float32, 1}, {"y", 4, bag::PointFieldType::float32, 1},
                  {"z", 8, bag::PointFieldType::float32, 1}};
  cloud.point_step = 12;
  cloud.row_step = width * 12;
  return cloud;
}

TEST(CloudToFrame, ACloudWithoutPointsIsAnEmptyFrameAtOnce) {
  for (const auto& [w, h] : {std::pair{0u, 2'000'000'000u}, std::pair{0u, 2u}, std::pair{5u, 0u}, std::pair{0u, 0u}}) {
    const auto start = std::chrono::steady_clock::now();
    const Frame frame = bag::cloud_to_frame(xyz_cloud(w, h), "empty", ReadLimits{});
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1)) << w << " x " << h;
    EXPECT_TRUE(frame.points.empty());
    EXPECT_EQ(frame.width, 0u) << w << " x " << h;
    EXPECT_EQ(frame.height, 1u) << w << " x " << h;
  }
}

}  // namespace
}  // namespace cbostm::test
