// Normals in frame files: our round trip in every encoding, PCL's writer read back by us, every real
// file with normals against PCL's PointNormal loader, and the rules for partial or malformed fields.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io_test_util.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace cbostm::test {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

std::string error_of(const fs::path& p) {
  try {
    const Frame f = read_frame(p);
    ADD_FAILURE() << p << " was read (" << f.size() << " points)";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    return e.what();
  }
  return {};
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

// Random unit normals, one per point, a few NaN (as a normal estimator leaves them).
std::vector<Eigen::Vector3f> random_normals(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = i % 97 == 5 ? Eigen::Vector3f::Constant(kNan) : Eigen::Vector3f(g(rng), g(rng), g(rng)).normalized();
  }
  return out;
}

std::size_t count_different(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) bad += !same_point(a[i], b[i]);
  return bad + (a.size() > b.size() ? a.size() - b.size() : b.size() - a.size());
}

Eigen::Vector3f nan_if_not_finite(const Eigen::Vector3f& v) {
  return v.allFinite() ? v : Eigen::Vector3f::Constant(kNan);
}

class NormalsRoundTrip : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(NormalsRoundTrip, PointsAndNormalsComeBackBitForBit) {
  TempDir t;
  Frame f = noisy_frame(64, 48, 0.05, 7);
  f.normals = random_normals(f.size(), 3);
  write_pcd(t / "n.pcd", f, GetParam());
  const std::string head = slurp(t / "n.pcd").substr(0, 200);
  EXPECT_HAS(head, "FIELDS x y z normal_x normal_y normal_z\n");

  const Frame g = read_frame(t / "n.pcd");
  EXPECT_EQ(g.width, 64u);
  EXPECT_EQ(g.height, 48u);
  EXPECT_EQ(count_different(g.points, f.points), 0u);
  EXPECT_EQ(count_different(g.normals, f.normals), 0u);

  // PCL's own loader sees the same normals.
  pcl::PointCloud<pcl::PointNormal> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(t.path() / "n.pcd", cloud), 0);
  ASSERT_EQ(cloud.size(), f.size());
  std::vector<Eigen::Vector3f> pcl_normals;
  for (const auto& p : cloud) pcl_normals.push_back(nan_if_not_finite(p.getNormalVector3fMap()));
  EXPECT_EQ(count_different(pcl_normals, f.normals), 0u);
}

TEST_P(NormalsRoundTrip, FrameWithoutNormalsStaysXyzOnly) {
  TempDir t;
  const Frame f = noisy_frame(10, 1, 0.0, 1);
  write_pcd(t / "p.pcd", f, GetParam());
  EXPECT_HAS(slurp(t / "p.pcd"), "FIELDS x y z\n");
  EXPECT_TRUE(read_frame(t / "p.pcd").normals.empty());
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, NormalsRoundTrip,
                         ::testing::Values(PcdEncoding::ascii, PcdEncoding::binary, PcdEncoding::binary_compressed));

TEST(NormalsWrite, WrongNumberOfNormalsIsRefusedAndNothingIsWritten) {
  TempDir t;
  Frame f = noisy_frame(10, 1, 0.0, 1);
  f.normals = random_normals(9, 1);
  try {
    write_pcd(t / "bad.pcd", f);
    ADD_FAILURE() << "written";
  } catch (const Error& e) {
    EXPECT_HAS(std::string(e.what()), (t / "bad.pcd").string() + ": cannot write: frame has 9 normals for 10 points");
  }
  EXPECT_FALSE(fs::exists(t / "bad.pcd"));
}

// PCL writes pcl::PointNormal as x y z normal_x normal_y normal_z curvature (PCD) and as
// x y z nx ny nz curvature (PLY); we read points and normals exactly as PCL stored them.
TEST(NormalsFromPcl, PointNormalCloudsWrittenByPclReadBackIdentically) {
  TempDir t;
  const Frame src = noisy_frame(40, 30, 0.05, 5);
  const std::vector<Eigen::Vector3f> normals = random_normals(src.size(), 9);
  pcl::PointCloud<pcl::PointNormal> cloud;
  cloud.width = src.width;
  cloud.height = src.height;
  cloud.is_dense = false;
  for (std::size_t i = 0; i < src.size(); ++i) {
    pcl::PointNormal p;
    p.getVector3fMap() = src.points[i];
    p.getNormalVector3fMap() = normals[i];
    p.curvature = 0.25f;
    cloud.push_back(p);
  }
  cloud.width = src.width;  // push_back makes the cloud one row
  cloud.height = src.height;
  ASSERT_EQ(pcl::io::savePCDFileASCII((t / "a.pcd").string(), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary((t / "b.pcd").string(), cloud), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed((t / "c.pcd").string(), cloud), 0);
  ASSERT_EQ(pcl::io::savePLYFileASCII((t / "a.ply").string(), cloud), 0);
  ASSERT_EQ(pcl::io::savePLYFileBinary((t / "b.ply").string(), cloud), 0);
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd", "a.ply", "b.ply"}) {
    SCOPED_TRACE(name);
    const fs::path p = t / name;
    const Frame f = read_frame(p);
    // PCL's ascii writers print 8 significant digits, one short of a float's round trip: there
    // the oracle is what PCL itself reads back from the file.
    pcl::PointCloud<pcl::PointNormal> back;
    ASSERT_EQ(p.extension() == ".pcd" ? pcl::io::loadPCDFile(p.string(), back) : pcl::io::loadPLYFile(p.string(), back),
              0);
    std::vector<Eigen::Vector3f> pcl_points, pcl_normals;
    for (const auto& q : back) {
      pcl_points.push_back(nan_if_not_finite(q.getVector3fMap()));
      pcl_normals.push_back(nan_if_not_finite(q.getNormalVector3fMap()));
    }
    EXPECT_EQ(count_different(f.points, pcl_points), 0u);
    EXPECT_EQ(count_different(f.normals, pcl_normals), 0u);
    if (name[0] != 'a') {
      EXPECT_EQ(count_different(f.points, src.points), 0u);
      EXPECT_EQ(count_different(f.normals, normals), 0u);
    }
    if (p.extension() == ".pcd") {
      EXPECT_EQ(f.width, src.width);
      EXPECT_EQ(f.height, src.height);
    }
  }
}

std::vector<fs::path> cloud_files(const fs::path& root) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".pcd" || ext == ".ply")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Every real file: normals exactly when PCL's blob has normal_x/y/z, and then PCL's values.
TEST(NormalsExternal, EveryFileAgainstPclPointNormal) {
  const fs::path root = external_data();
  if (root.empty()) GTEST_SKIP() << "no external data at " << CBOSTM_EXTERNAL_DATA;
  std::size_t with_normals = 0;
  for (const fs::path& p : cloud_files(root)) {
    SCOPED_TRACE(p.string());
    pcl::PCLPointCloud2 blob;
    const int rc =
        p.extension() == ".pcd" ? pcl::io::loadPCDFile(p.string(), blob) : pcl::io::loadPLYFile(p.string(), blob);
    if (rc != 0) continue;  // files PCL cannot read are the other tests' business
    if (!expected_refusal(p).empty()) continue;  // read by PCL into a blob, but no x/y/z: refused by us
    const auto has = [&](const char* n) {
      return std::any_of(blob.fields.begin(), blob.fields.end(), [&](const auto& f) { return f.name == n; });
    };
    const Frame f = read_frame(p);
    if (!(has("normal_x") && has("normal_y") && has("normal_z"))) {
      EXPECT_TRUE(f.normals.empty());
      continue;
    }
    ++with_normals;
    pcl::PointCloud<pcl::PointNormal> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    ASSERT_EQ(cloud.size(), f.size());
    std::vector<Eigen::Vector3f> want;
    for (const auto& q : cloud) want.push_back(nan_if_not_finite(q.getNormalVector3fMap()));
    EXPECT_EQ(count_different(f.normals, want), 0u);
  }
  // table_normals (binary_compressed), sac_plane_test and bun0 (ascii), colored_cloud and the two
  // 3dmatch fragments (binary), color.ply (binary) and test_sample_wrong_format.ply (ascii).
  EXPECT_GE(with_normals, 8u);
}

const std::string kHead = "# .PCD v0.7\nVERSION 0.7\n";

// Decision: normal_x/y/z are normals only all together. A lone normal_x (or two of three) is an
// ordinary extra field, skipped as before normals were read, so such files keep reading.
TEST(NormalsRules, PartialNormalFieldsAreNotNormals) {
  TempDir t;
  spit(t / "one.pcd", kHead + "FIELDS x y z normal_x\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                              "POINTS 2\nDATA ascii\n1 2 3 0.5\n4 5 6 1\n");
  const Frame one = read_frame(t / "one.pcd");
  EXPECT_EQ(one.size(), 2u);
  EXPECT_TRUE(one.normals.empty());
  spit(t / "two.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nproperty float nx\nproperty uchar ny\nend_header\n1 2 3 0.5 7\n");
  const Frame two = read_frame(t / "two.ply");
  EXPECT_EQ(two.size(), 1u);
  EXPECT_TRUE(two.normals.empty());
}

TEST(NormalsRules, MalformedNormalFieldsNameTheFileLineAndField) {
  TempDir t;
  spit(t / "type.pcd", kHead + "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F U F F\n"
                               "COUNT 1 1 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 0 0 1\n");
  EXPECT_HAS(error_of(t / "type.pcd"),
             "header line 5: TYPE: field 'normal_x' is U 4; normal_x, normal_y and normal_z must be F");
  spit(t / "count.pcd", kHead + "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
                                "COUNT 1 1 1 1 2 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n" +
                                std::string(28, '\0'));
  EXPECT_HAS(error_of(t / "count.pcd"), "header line 6: COUNT: field 'normal_y' has COUNT 2");
  spit(t / "word.pcd", kHead + "FIELDS x y z normal_x normal_y normal_z\nSIZE 4 4 4 4 4 4\nTYPE F F F F F F\n"
                               "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 0 up 1\n");
  EXPECT_HAS(error_of(t / "word.pcd"), "data: line 10: normal_y value 'up' is not a number");
  spit(t / "int.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nproperty float nx\nproperty float ny\nproperty int nz\nend_header\n"
                      "1 2 3 0 0 1\n");
  EXPECT_HAS(error_of(t / "int.ply"), "vertex property 'nz' is int; nx, ny and nz must be float or double");
}

TEST(NormalsRules, DoubleAndNonFiniteNormals) {
  TempDir t;
  spit(t / "d.pcd", kHead + "FIELDS normal_x normal_y normal_z x y z\nSIZE 8 8 8 4 4 4\nTYPE F F F F F F\n"
                            "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n0 0 1 1 2 3\nnan 0 1 4 5 6\n0.6 inf 0 7 8 9\n");
  const Frame f = read_frame(t / "d.pcd");
  ASSERT_EQ(f.normals.size(), 3u);
  EXPECT_EQ(f.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_TRUE(f.normals[1].array().isNaN().all());
  EXPECT_TRUE(f.normals[2].array().isNaN().all());
  EXPECT_EQ(f.points[2], Eigen::Vector3f(7, 8, 9));
}

}  // namespace
}  // namespace cbostm::test
