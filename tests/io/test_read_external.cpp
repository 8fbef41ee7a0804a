// read_frame on every real PCD/PLY file in the external data folder, checked against an
// independent decoder and against PCL's typed loader.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io_test_util.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace cbostm::test {
namespace {

fs::path ext_or_skip() { return external_data(); }

#define REQUIRE_EXTERNAL(var)                                                   \
  const fs::path var = ext_or_skip();                                           \
  if (var.empty()) GTEST_SKIP() << "no external data at " << CBOSTM_EXTERNAL_DATA

std::vector<fs::path> files_with(const fs::path& root, const std::vector<std::string>& exts) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    if (std::find(exts.begin(), exts.end(), e.path().extension().string()) != exts.end()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_same_points(const std::vector<Eigen::Vector3f>& got, const std::vector<Eigen::Vector3f>& want,
                        const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (!same_point(got[i], want[i]) && bad++ < 3) {
      ADD_FAILURE() << what << " point " << i << ": got " << got[i].transpose() << " want " << want[i].transpose();
    }
  }
  EXPECT_EQ(bad, 0u) << what;
}

// PCL's typed loader as a second oracle: it maps fields by name, so offsets are its own work.
template <typename Loader>
void expect_matches_pcl(const Frame& f, const fs::path& p, Loader load) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(load(p.string(), cloud), 0) << p;
  ASSERT_EQ(f.size(), cloud.size()) << p;
  std::vector<Eigen::Vector3f> want(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    want[i] = cloud[i].getVector3fMap();
    if (!want[i].allFinite()) want[i].setConstant(std::numeric_limits<float>::quiet_NaN());
  }
  expect_same_points(f.points, want, p.string() + " vs PCL");
}

TEST(ReadExternal, EveryPcdMatchesIndependentDecoderAndPcl) {
  REQUIRE_EXTERNAL(root);
  const auto files = files_with(root, {".pcd"});
  ASSERT_GE(files.size(), 30u);
  for (const auto& p : files) {
    SCOPED_TRACE(p.string());
    if (const std::string why = expected_refusal(p); !why.empty()) {
      EXPECT_THROW(
          try { (void)read_frame(p); } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
            throw;
          },
          Error);
      continue;
    }
    const Frame f = read_frame(p);
    const Decoded d = decode_pcd_independently(p);
    EXPECT_EQ(f.width, d.points.empty() ? 0u : d.width);
    EXPECT_EQ(f.height, d.points.empty() ? 1u : d.height);
    EXPECT_EQ(f.source, p.string());
    expect_same_points(f.points, d.points, p.string());
    expect_matches_pcl(f, p, [](const std::string& s, auto& c) { return pcl::io::loadPCDFile(s, c); });

    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::io::loadPCDFile(p.string(), cloud);
    const Eigen::Quaterniond q(f.W_T_S.linear());
    EXPECT_NEAR(q.angularDistance(cloud.sensor_orientation_.cast<double>().normalized()), 0.0, 1e-6);
    EXPECT_TRUE(f.W_T_S.translation().isApprox(cloud.sensor_origin_.head<3>().cast<double>(), 1e-9) ||
                f.W_T_S.translation().norm() == 0.0);
  }
}

TEST(ReadExternal, EveryPlyMatchesPcl) {
  REQUIRE_EXTERNAL(root);
  const auto files = files_with(root, {".ply"});
  ASSERT_GE(files.size(), 5u);
  for (const auto& p : files) {
    SCOPED_TRACE(p.string());
    const Frame f = read_frame(p);
    EXPECT_EQ(f.height, 1u);
    EXPECT_EQ(f.width, f.size());
    EXPECT_TRUE(f.W_T_S.isApprox(Eigen::Isometry3d::Identity()));
    expect_matches_pcl(f, p, [](const std::string& s, auto& c) { return pcl::io::loadPLYFile(s, c); });
  }
}

TEST(ReadExternal, Office1IsAnOrganisedKinectFrame) {
  REQUIRE_EXTERNAL(root);
  const Frame f = read_frame(root / "pcl-test-kinect/office1.pcd");
  EXPECT_EQ(f.width, 640u);
  EXPECT_EQ(f.height, 480u);
  EXPECT_TRUE(f.organised());
  EXPECT_EQ(count_nan(f.points), 52744u);  // per its SOURCE.md
  // VIEWPOINT 0 0 0 0 1 0 0: qx = 1, a half turn about x (the OpenNI grabber's convention).
  EXPECT_TRUE(f.W_T_S.linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12));
  EXPECT_TRUE(f.W_T_S.translation().isZero());
}

TEST(ReadExternal, MugSceneNanCountMatchesSourceNotes) {
  REQUIRE_EXTERNAL(root);
  const Frame f = read_frame(root / "pcl-test-kinect/table_scene_mug_stereo_textured.pcd");
  EXPECT_EQ(f.width, 640u);
  EXPECT_EQ(f.height, 480u);
  EXPECT_EQ(count_nan(f.points), 97920u);
}

TEST(ReadExternal, MosdLabelFirstFramesHaveNanExactlyWhereLabelIsZero) {
  REQUIRE_EXTERNAL(root);
  for (const char* name : {"test/test20.pcd", "test/test0.pcd", "learn/learn17.pcd"}) {
    const fs::path p = root / "pcl-data-mosd" / name;
    SCOPED_TRACE(p.string());
    const Frame f = read_frame(p);
    EXPECT_EQ(f.width, 640u);
    EXPECT_EQ(f.height, 480u);
    pcl::PointCloud<pcl::PointXYZL> labelled;
    ASSERT_EQ(pcl::io::loadPCDFile(p.string(), labelled), 0);
    ASSERT_EQ(labelled.size(), f.size());
    std::size_t mismatch = 0, nan = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      nan += f.points[i].hasNaN();
      mismatch += f.points[i].hasNaN() != (labelled[i].label == 0);
    }
    EXPECT_EQ(mismatch, 0u);
    EXPECT_GT(nan, 50000u);  // "about 100k per frame"
  }
}

TEST(ReadExternal, OddLayouts) {
  REQUIRE_EXTERNAL(root);
  const fs::path k = root / "pcl-test-kinect";
  {
    // FIELDS fpfh _ x y z, COUNT 33 10 1 1 1, the padding field typed F with SIZE 1.
    const Frame f = read_frame(k / "odd_headers/complex_ascii.pcd");
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f.points[0], Eigen::Vector3f(-69.234001f, -65.460999f, 19.173f));
  }
  {
    const Frame f = read_frame(k / "odd_headers/v.pcd");
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f.points[0], Eigen::Vector3f(1, 1, 1));
    EXPECT_EQ(f.points[1], Eigen::Vector3f(2, 2, 2));
  }
  {
    // WIDTH 1 HEIGHT 1000, rgb typed U.
    const Frame f = read_frame(k / "colored_cloud.pcd");
    EXPECT_EQ(f.width, 1u);
    EXPECT_EQ(f.height, 1000u);
  }
  {
    // VERSION .5 without VIEWPOINT.
    const Frame f = read_frame(k / "bun4.pcd");
    EXPECT_EQ(f.size(), 361u);
    EXPECT_EQ(f.points[0], Eigen::Vector3f(0.053026f, 0.11349f, 0.077131f));
    EXPECT_TRUE(f.W_T_S.isApprox(Eigen::Isometry3d::Identity()));
  }
  {
    const Frame f = read_frame(root / "rosi-training-table/table_normals.pcd");
    EXPECT_EQ(f.size(), 654u);
    const Frame g = read_frame(root / "rosi-training-table/only_table.pcd");
    // The same 654 table points, once with normals in front of x y z.
    expect_same_points(f.points, g.points, "table_normals vs only_table");
  }
  {
    const Frame f = read_frame(k / "kiwi_qvga/inputCloud0.pcd");
    EXPECT_EQ(f.width, 320u);
    EXPECT_EQ(f.height, 240u);
  }
}

// What PCL's own test_io.cpp asserts about its fixtures (pcl-test-io-fixtures/EXPECTED.md).
TEST(ReadExternal, PclTestIoFixtures) {
  REQUIRE_EXTERNAL(root);
  const fs::path d = root / "pcl-test-io-fixtures";
  if (!fs::is_directory(d)) GTEST_SKIP() << "no " << d;
  {
    const Frame f = read_frame(d / "complex_ascii.pcd");
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f.points[0], Eigen::Vector3f(-69.234001f, -65.460999f, 19.173f));
  }
  for (const char* name : {"incomplete_ascii.pcd", "incomplete_height_ascii.pcd"}) {
    const Frame f = read_frame(d / name);
    EXPECT_EQ(f.width, 2u) << name;
    EXPECT_EQ(f.height, 1u) << name;
    EXPECT_EQ(f.size(), 2u) << name;
  }
}

TEST(ReadExternal, PlyFilesAgainstTheirOwnBytes) {
  REQUIRE_EXTERNAL(root);
  const fs::path o = root / "open3d-rgbd-formats/ply_headers";
  {
    const Frame f = read_frame(o / "test_sample_ascii.ply");
    ASSERT_EQ(f.size(), 7u);
    EXPECT_EQ(f.points[1], Eigen::Vector3f(0.053054f, 8.38004f, -0.198f));
    EXPECT_EQ(f.points[6], Eigen::Vector3f(0.198f, 8.38004f, -0.053054f));
  }
  {
    // A `char` property between z and the normals must not shift anything.
    const Frame f = read_frame(o / "test_sample_wrong_format.ply");
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f.points[0], Eigen::Vector3f(0, 0, -1));
    EXPECT_EQ(f.points[1], Eigen::Vector3f(0.7236f, -0.52572f, -0.447215f));
  }
  for (const auto& [file, count, stride] : {std::tuple{root / "pcl-test-kinect/cube.ply", 24u, 12u},
                                             std::tuple{o / "color.ply", 3017u, 28u}}) {
    SCOPED_TRACE(file.string());
    const std::string bytes = slurp(file);
    const std::size_t body = bytes.find("end_header\n") + 11;
    const Frame f = read_frame(file);
    ASSERT_EQ(f.size(), count);
    for (std::size_t i = 0; i < count; ++i) {
      Eigen::Vector3f want;
      std::memcpy(want.data(), bytes.data() + body + i * stride, 12);
      EXPECT_EQ(f.points[i], want) << i;
    }
  }
}

TEST(ReadExternal, NonCloudFilesAreRefusedByExtension) {
  REQUIRE_EXTERNAL(root);
  // A depth image is refused too, saying what it lacks (read_depth_frame reads it).
  for (const auto& [name, why] : std::vector<std::pair<std::string, std::string>>{
           {"ycbv-frame629/depth_000629.png", "a depth image needs pinhole intrinsics"},
           {"jsk-watercan-bag/watercan.bag", "unknown extension"},
           {"pcl-test-kinect/bun0_to_bun4_gt.txt", "unknown extension"}}) {
    const fs::path p = root / name;
    try {
      (void)read_frame(p);
      ADD_FAILURE() << p << " was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cbostm::test
