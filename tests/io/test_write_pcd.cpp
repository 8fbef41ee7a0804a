// write_pcd: bit-exact round trips in all three encodings, PCL reads what we write, and a failed
// write leaves nothing behind.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io_test_util.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <csignal>
#include <sys/resource.h>
#include <unistd.h>

namespace cbostm::test {
namespace {

class WriteRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

std::vector<fs::path> leftovers(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path());
  }
  return out;
}

TEST_P(WriteRoundTrip, OrganisedNoisyFrameWithNans) {
  TempDir t;
  const Frame f = noisy_frame(640, 480, 0.05, 11);
  const std::size_t nan = count_nan(f.points);
  ASSERT_GT(nan, 0.04 * f.size());
  ASSERT_LT(nan, 0.06 * f.size());
  const fs::path p = t / "sub/dir/frame.pcd";  // parent directories are created
  write_pcd(p, f, GetParam());
  EXPECT_TRUE(leftovers(p.parent_path()).empty());

  const Frame g = read_frame(p);
  EXPECT_EQ(g.width, 640u);
  EXPECT_EQ(g.height, 480u);
  ASSERT_EQ(g.size(), f.size());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < f.size(); ++i) bad += !same_point(f.points[i], g.points[i]);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(count_nan(g.points), nan);
  EXPECT_TRUE(g.W_T_S.isApprox(f.W_T_S, 1e-12)) << g.W_T_S.matrix() << "\n" << f.W_T_S.matrix();

  // Independent decoder and PCL's own loader read the same.
  const Decoded d = decode_pcd_independently(p);
  ASSERT_EQ(d.points.size(), f.size());
  bad = 0;
  for (std::size_t i = 0; i < f.size(); ++i) bad += !same_point(f.points[i], d.points[i]);
  EXPECT_EQ(bad, 0u);

  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(p.string(), cloud), 0);
  EXPECT_EQ(cloud.width, 640u);
  EXPECT_EQ(cloud.height, 480u);
  ASSERT_EQ(cloud.size(), f.size());
  bad = 0;
  for (std::size_t i = 0; i < f.size(); ++i) bad += !same_point(f.points[i], cloud[i].getVector3fMap());
  EXPECT_EQ(bad, 0u);
  EXPECT_TRUE(cloud.sensor_origin_.head<3>().isApprox(f.W_T_S.translation().cast<float>(), 1e-6f));
  EXPECT_NEAR(cloud.sensor_orientation_.angularDistance(Eigen::Quaternionf(f.W_T_S.linear().cast<float>())), 0.0,
              1e-5);
}

TEST_P(WriteRoundTrip, UnorganisedAndEmptyFrames) {
  TempDir t;
  Frame f = noisy_frame(100, 1, 0.1, 2);
  f.W_T_S = Eigen::Isometry3d::Identity();
  write_pcd(t / "u.pcd", f, GetParam());
  const Frame g = read_frame(t / "u.pcd");
  EXPECT_EQ(g.width, 100u);
  EXPECT_EQ(g.height, 1u);
  EXPECT_FALSE(g.organised());
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_TRUE(same_point(f.points[i], g.points[i])) << i;
  EXPECT_TRUE(g.W_T_S.isApprox(Eigen::Isometry3d::Identity()));

  Frame empty;
  write_pcd(t / "e.pcd", empty, GetParam());
  const Frame e = read_frame(t / "e.pcd");
  EXPECT_EQ(e.size(), 0u);
  EXPECT_EQ(e.width, 0u);
  // PCL reads it as an empty cloud. Into its blob, not a PointCloud<PointXYZ>: PCL 1.13's
  // fromPCLPointCloud2 takes &cloud[0] of the empty cloud, which UBSan reports (in PCL's header).
  pcl::PCLPointCloud2 blob;
  EXPECT_EQ(pcl::PCDReader().read((t / "e.pcd").string(), blob), 0);
  EXPECT_EQ(static_cast<std::size_t>(blob.width) * blob.height, 0u);
  EXPECT_TRUE(blob.data.empty());
}

TEST_P(WriteRoundTrip, OverwritesAnExistingFileWhole) {
  TempDir t;
  write_pcd(t / "f.pcd", noisy_frame(64, 48, 0.0, 1), GetParam());
  const Frame small = noisy_frame(8, 6, 0.0, 2);
  write_pcd(t / "f.pcd", small, GetParam());
  EXPECT_EQ(read_frame(t / "f.pcd").size(), small.size());
  EXPECT_TRUE(leftovers(t.path()).empty());
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, WriteRoundTrip,
                         ::testing::Values(PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed),
                         [](const auto& info) {
                           switch (info.param) {
                             case PcdEncoding::ascii: return std::string("ascii");
                             case PcdEncoding::binary: return std::string("binary");
                             default: return std::string("binary_compressed");
                           }
                         });

std::string write_error(const fs::path& p, const Frame& f) {
  try {
    write_pcd(p, f);
    ADD_FAILURE() << "wrote " << p;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    return e.what();
  }
  return {};
}

TEST(WriteFailure, ParentIsAFile) {
  TempDir t;
  spit(t / "file", "x");
  const fs::path p = t / "file/frame.pcd";
  write_error(p, noisy_frame(4, 3, 0.0, 1));
  EXPECT_EQ(slurp(t / "file"), "x");
  EXPECT_TRUE(leftovers(t.path()).empty());
}

TEST(WriteFailure, TargetIsADirectoryAndTheTempFileIsRemoved) {
  TempDir t;
  fs::create_directories(t / "frame.pcd/inside");
  write_error(t / "frame.pcd", noisy_frame(4, 3, 0.0, 1));
  EXPECT_TRUE(fs::is_directory(t / "frame.pcd/inside"));
  EXPECT_TRUE(leftovers(t.path()).empty());
}

TEST(WriteFailure, ReadOnlyDirectory) {
  TempDir t;
  fs::create_directories(t / "ro");
  fs::permissions(t / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::access((t / "ro").c_str(), W_OK) == 0) GTEST_SKIP() << "running with rights that ignore directory modes";
  write_error(t / "ro/frame.pcd", noisy_frame(4, 3, 0.0, 1));
  EXPECT_TRUE(fs::is_empty(t / "ro"));
}

// A write that fails half-way (the file-size limit stands in for a full disk, and works even
// for root): the old file stays as it was and no temp file is left.
TEST(WriteFailure, DiskFullHalfWayLeavesTheOldFile) {
  TempDir t;
  const Frame small = noisy_frame(4, 3, 0.0, 1);
  write_pcd(t / "f.pcd", small, PcdEncoding::binary);
  const std::string before = slurp(t / "f.pcd");
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  rlimit lim = old;
  lim.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &lim), 0);
  const std::string e = write_error(t / "f.pcd", noisy_frame(640, 480, 0.05, 2));
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(e.find("cannot write"), std::string::npos) << e;
  EXPECT_EQ(slurp(t / "f.pcd"), before);
  EXPECT_TRUE(leftovers(t.path()).empty());
}

TEST(WriteFailure, InconsistentFrames) {
  TempDir t;
  Frame f = noisy_frame(4, 3, 0.0, 1);
  f.height = 4;
  EXPECT_NE(write_error(t / "a.pcd", f).find("frame has 12 points but width x height = 4 x 4 = 16"),
            std::string::npos);
  f.height = 3;
  f.W_T_S.linear() *= 2.0;
  EXPECT_NE(write_error(t / "b.pcd", f).find("not a finite rigid transform"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(t.path()));
}

}  // namespace
}  // namespace cbostm::test
