// The real bag of ../shared/data/external/jsk-watercan-bag (see its SOURCE.md): one padded
// PointCloud2 (x y z at 0/4/8, rgb at 16, point_step 32) in frame /ground, and ~3,500 TF messages
// of two types (tf2_msgs/TFMessage and the older tf/tfMessage) on one topic over 6 connections.
// The expected values were decoded independently, with Debian's Python rosbag and struct.unpack.
// The cloud is stamped 5.6 s before the bag's first TF message, so its pose needs a tolerance.
#include <cbostm/bag/bag_frames.hpp>

#include "error_of.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace cbostm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kBag = fs::path(CBOSTM_EXTERNAL_DATA) / "jsk-watercan-bag/watercan.bag";
const std::string kTopic = "/euclidean_cluster_indices_decomposer/output00";

class WatercanBag : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!bag_support_built()) GTEST_SKIP() << "built without rosbag support (CBOSTM_WITH_ROS=OFF)";
    if (!fs::exists(kBag)) GTEST_SKIP() << kBag << " not present";
  }
};

TEST_F(WatercanBag, TopicsTypesAndCounts) {
  const auto topics = BagReader(kBag).topics();
  ASSERT_EQ(topics.size(), 2U);
  EXPECT_EQ(topics[0].name, kTopic);
  EXPECT_EQ(topics[0].type, "sensor_msgs/PointCloud2");
  EXPECT_EQ(topics[0].messages, 1U);
  EXPECT_EQ(topics[1].name, "/tf");
  EXPECT_EQ(topics[1].type, "tf/tfMessage|tf2_msgs/TFMessage");
  EXPECT_EQ(topics[1].messages, 3532U);
}

TEST_F(WatercanBag, ThePaddedCloudPointForPoint) {
  BagReadOptions options;
  options.topic = kTopic;
  options.tf_tolerance = 10.0;
  const std::vector<Frame> frames = BagReader(kBag).read_frames(options);
  ASSERT_EQ(frames.size(), 1U);
  const Frame& f = frames[0];
  EXPECT_EQ(f.width, 13966U);
  EXPECT_EQ(f.height, 1U);
  ASSERT_EQ(f.points.size(), 13966U);
  EXPECT_EQ(f.source, kBag.string() + ":" + kTopic + "@1527240251.981310000");
  ASSERT_TRUE(f.stamp);
  EXPECT_NEAR(*f.stamp, 1527240251.98131, 1e-6);
  const std::vector<std::pair<std::size_t, Eigen::Vector3f>> want = {
      {0, {0.8808155059814453f, 0.005247104912996292f, 0.895045816898346f}},
      {1, {0.8808525800704956f, 0.0034402869641780853f, 0.8950102925300598f}},
      {6983, {0.7111550569534302f, 0.2437460720539093f, 0.8956817388534546f}},
      {13965, {0.7197052240371704f, 0.1736617386341095f, 0.7482658624649048f}}};
  for (const auto& [i, p] : want) EXPECT_EQ(f.points[i], p) << i;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : f.points) {
    ASSERT_TRUE(p.allFinite());
    mean += p.cast<double>();
  }
  mean /= static_cast<double>(f.points.size());
  EXPECT_NEAR(mean.x(), 0.7492146707700996, 1e-6);
  EXPECT_NEAR(mean.y(), 0.20045869487316295, 1e-6);
  EXPECT_NEAR(mean.z(), 0.85436242090739, 1e-6);
}

// Its stamp is before any TF: refused, in tf2's words, unless a tolerance is given.
TEST_F(WatercanBag, NoTfAtTheCloudsStamp) {
  BagReadOptions options;
  options.topic = kTopic;
  std::vector<BagMessage> got;
  BagReader(kBag).read(options, [&](BagMessage&& m) {
    got.push_back(std::move(m));
    return true;
  });
  ASSERT_EQ(got.size(), 1U);
  EXPECT_FALSE(got[0].frame);
  EXPECT_THAT(got[0].refusal,
              HasSubstr(kBag.string() + ":" + kTopic + "@1527240251.981310000: no transform from '/ground' to the "
                        "world frame 'map' in the bag's /tf and /tf_static at 1527240251.981310000: Lookup would "
                        "require extrapolation 5.604034971s into the past."));
  options.tf_tolerance = 5.0;
  EXPECT_THAT(test::error_of([&] { (void)BagReader(kBag).read_frames(options); }),
              HasSubstr("; nor any within the tolerance of 5 s"));
}

// /ground -> BODY -> odom -> odom_init -> biped_odom_particle -> map, through both TF message
// types, at the first /tf stamp after the cloud's at which the whole chain is known. The expected
// pose was composed independently (Python rosbag, each edge interpolated linearly and by slerp).
TEST_F(WatercanBag, TheSensorPoseThroughFiveTransforms) {
  BagReadOptions options;
  options.topic = kTopic;
  options.tf_tolerance = 10.0;
  const BagReader reader(kBag);
  std::vector<BagMessage> got;
  reader.read(options, [&](BagMessage&& m) {
    got.push_back(std::move(m));
    return true;
  });
  ASSERT_EQ(got.size(), 1U);
  ASSERT_TRUE(got[0].frame) << got[0].refusal;
  EXPECT_NEAR(got[0].tf_offset, 5.619263062, 1e-9);
  const Eigen::Isometry3d W_T_S = got[0].frame->W_T_S;
  Eigen::Matrix<double, 3, 4> want;
  want << 0.987771341, 0.122165405, 0.096867914, -0.313821901,  //
      -0.124475060, 0.992056772, 0.018147180, -0.214674156,    //
      -0.093881512, -0.029982904, 0.995131794, 0.085894136;
  EXPECT_LT((W_T_S.matrix().topRows<3>() - want).cwiseAbs().maxCoeff(), 1e-6) << W_T_S.matrix();
  // A frame on the way gives another transform; the cloud's own frame, none.
  options.world_frame = "odom";
  const Eigen::Isometry3d odom_T_S = reader.read_frames(options)[0].W_T_S;
  EXPECT_FALSE(odom_T_S.isApprox(W_T_S, 1e-6));
  options.world_frame = "ground";
  EXPECT_TRUE(reader.read_frames(options)[0].W_T_S.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

}  // namespace
}  // namespace cbostm
