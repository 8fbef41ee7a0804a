// Bad input made in a scratch directory: every case is refused with a cbostm::Error that names
// the file (and the header line where one is promised), or read with the documented meaning.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace cbostm::test {
namespace {

// The message of the Error read_frame throws; fails the test when it does not throw one.
std::string error_of(const fs::path& p) {
  try {
    const Frame f = read_frame(p);
    ADD_FAILURE() << p << " was read (" << f.size() << " points)";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << p << " threw a non-cbostm exception: " << e.what();
  }
  return {};
}

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

const std::string kHeadXyz =
    "# .PCD v0.7 - Point Cloud Data file format\n"
    "VERSION 0.7\n"
    "FIELDS x y z\n"
    "SIZE 4 4 4\n"
    "TYPE F F F\n"
    "COUNT 1 1 1\n";

std::string pcd(const std::string& shape, const std::string& data, const std::string& body) {
  return kHeadXyz + shape + "VIEWPOINT 0 0 0 1 0 0 0\n" + data + body;
}

TEST(ReadErrors, MissingDirectoryEmptyUnknownExtension) {
  TempDir t;
  EXPECT_HAS(error_of(t / "nope.pcd"), "no such file");
  fs::create_directories(t / "dir.pcd");
  EXPECT_HAS(error_of(t / "dir.pcd"), "is a directory");
  spit(t / "empty.pcd", "");
  EXPECT_HAS(error_of(t / "empty.pcd"), "empty file");
  spit(t / "empty.ply", "");
  EXPECT_HAS(error_of(t / "empty.ply"), "empty file");
  spit(t / "cloud.xyz", "1 2 3\n");
  EXPECT_HAS(error_of(t / "cloud.xyz"), "unknown extension");
  spit(t / "noext", "1 2 3\n");
  EXPECT_HAS(error_of(t / "noext"), "unknown extension");
}

TEST(ReadErrors, GarbageBytes) {
  TempDir t;
  std::mt19937 rng(7);
  std::string junk(4096, '\0');
  for (auto& c : junk) c = static_cast<char>(rng());
  spit(t / "junk.pcd", junk);
  EXPECT_HAS(error_of(t / "junk.pcd"), "header line");
  spit(t / "junk.ply", junk);
  EXPECT_HAS(error_of(t / "junk.ply"), "not a PLY file");
  spit(t / "text.pcd", "hello world\nthis is not a point cloud\n");
  EXPECT_HAS(error_of(t / "text.pcd"), "header line 1: hello: unknown header key");
}

TEST(ReadErrors, HeaderMistakesNameTheLineAndKey) {
  TempDir t;
  const auto check = [&](const std::string& file, const std::string& text, const std::string& expect) {
    spit(t / file, text);
    EXPECT_HAS(error_of(t / file), expect);
  };
  check("wh.pcd", pcd("WIDTH 10\nHEIGHT 2\n", "POINTS 30\nDATA ascii\n", ""),
        "header line 10: POINTS: 30 points, but WIDTH x HEIGHT = 10 x 2 = 20");
  check("sizecount.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 3: SIZE: 2 entries but FIELDS (line 2) has 3");
  check("typecount.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 4: TYPE: 4 entries");
  check("countcount.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 5: COUNT: 2 entries");
  check("badsize.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 3: SIZE: field 'z' has size '3'");
  check("f2.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 4: TYPE: field 'z' is F with SIZE 2");
  check("ux.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 4: TYPE: field 'x' is U 4; x, y and z must be F");
  check("noxyz.pcd",
        "VERSION 0.7\nFIELDS a b rgb\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 2: FIELDS: no x/y/z fields (missing: x y z");
  check("noz.pcd", "VERSION 0.7\nFIELDS x y rgb\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "no x/y/z fields (missing: z");
  check("version.pcd", "VERSION 2.0\nFIELDS x y z\n", "header line 1: VERSION: unsupported version '2.0'");
  check("twice.pcd", pcd("WIDTH 1\nWIDTH 1\n", "POINTS 1\nDATA ascii\n", "1 2 3\n"),
        "header line 8: WIDTH: given twice (first on line 7)");
  check("viewpoint.pcd", kHeadXyz + "WIDTH 1\nVIEWPOINT 0 0 0 1 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 8: VIEWPOINT: needs 7 values");
  check("zeroq.pcd", kHeadXyz + "WIDTH 1\nVIEWPOINT 0 0 0 0 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n",
        "header line 8: VIEWPOINT: the quaternion qw qx qy qz is zero");
  check("width.pcd", pcd("WIDTH ten\n", "POINTS 10\nDATA ascii\n", ""), "header line 7: WIDTH: 'ten' is not");
  check("data.pcd", pcd("WIDTH 1\n", "POINTS 1\nDATA zip\n", "1 2 3\n"),
        "header line 10: DATA: unknown encoding 'zip'");
  check("nodata.pcd", pcd("WIDTH 1\n", "POINTS 1\n", ""), "DATA: the header has no DATA line");
  check("order.pcd", "VERSION 0.7\nSIZE 4 4 4\nFIELDS x y z\n", "header line 2: SIZE: comes before FIELDS");
  check("nopoints.pcd", kHeadXyz + "WIDTH 1\nDATA ascii\n1 2 3\n", "header line 8: POINTS: missing before DATA");
  check("dupfield.pcd", "VERSION 0.7\nFIELDS x y z x\n", "header line 2: FIELDS: field 'x' appears twice");
}

fs::path truncated_copy(const fs::path& from, const fs::path& to, std::size_t keep) {
  const std::string bytes = slurp(from);
  spit(to, bytes.substr(0, std::min(keep, bytes.size())));
  return to;
}

TEST(ReadErrors, TruncatedCopiesOfRealFiles) {
  const fs::path ext = external_data();
  if (ext.empty()) GTEST_SKIP() << "no external data";
  TempDir t;
  // binary: kiwi QVGA, cut in half.
  {
    const fs::path src = ext / "pcl-test-kinect/kiwi_qvga/inputCloud0.pcd";
    const auto p = truncated_copy(src, t / "kiwi_half.pcd", fs::file_size(src) / 2);
    EXPECT_HAS(error_of(p), "data: binary section has");
  }
  // binary_compressed: office1 cut in half, and cut right after the DATA line.
  {
    const fs::path src = ext / "pcl-test-kinect/office1.pcd";
    const auto p = truncated_copy(src, t / "office_half.pcd", fs::file_size(src) / 2);
    EXPECT_HAS(error_of(p), "data: compressed block is");
    const std::string bytes = slurp(src);
    const std::size_t body = bytes.find("DATA binary_compressed\n") + 23;
    const auto q = truncated_copy(src, t / "office_header_only.pcd", body + 3);
    EXPECT_HAS(error_of(q), "too few for its 8-byte size header");
  }
  // ascii: bun0 cut in half (mid-line) and cut at a line end.
  {
    const fs::path src = ext / "pcl-test-kinect/bun0.pcd";
    const std::string bytes = slurp(src);
    std::size_t cut = bytes.size() / 2;
    while (bytes[cut] == '\n') ++cut;
    const auto p = truncated_copy(src, t / "bun_mid.pcd", cut);
    const std::string e = error_of(p);
    EXPECT_TRUE(e.find("values, expected 7") != std::string::npos || e.find("only") != std::string::npos) << e;
    const std::size_t line_end = bytes.rfind('\n', cut) + 1;
    const auto q = truncated_copy(src, t / "bun_lines.pcd", line_end);
    EXPECT_HAS(error_of(q), "POINTS says 397 but the ascii data has only");
  }
  // A binary PLY cut short.
  {
    const fs::path src = ext / "open3d-rgbd-formats/ply_headers/color.ply";
    const auto p = truncated_copy(src, t / "color_half.ply", fs::file_size(src) / 3);
    EXPECT_HAS(error_of(p), "file truncated?");
  }
}

// Every prefix of a small file is either refused with an Error naming it or, when only the end
// of the last line is missing, read in full: never a crash, never a short cloud.
TEST(ReadErrors, EveryTruncationOfSmallFilesIsHandled) {
  TempDir t;
  const Frame f = noisy_frame(4, 3, 0.2, 3);
  write_pcd(t / "small_c.pcd", f, PcdEncoding::binary_compressed);
  write_pcd(t / "small_b.pcd", f, PcdEncoding::binary);
  write_pcd(t / "small_a.pcd", f, PcdEncoding::ascii);
  std::vector<fs::path> sources = {t / "small_c.pcd", t / "small_b.pcd", t / "small_a.pcd"};
  const fs::path ext = external_data();
  if (!ext.empty()) {
    sources.push_back(ext / "pcl-test-kinect/odd_headers/complex_ascii.pcd");
    sources.push_back(ext / "pcl-test-kinect/cube.ply");
    sources.push_back(ext / "open3d-rgbd-formats/ply_headers/test_sample_wrong_format.ply");
  }
  for (const auto& src : sources) {
    const std::string bytes = slurp(src);
    const std::size_t full = read_frame(src).size();
    // Every cut inside the header and just after it; further on, every 5th byte and the last.
    const std::size_t data_line = bytes.find(src.extension() == ".ply" ? "end_header" : "DATA");
    ASSERT_NE(data_line, std::string::npos) << src;
    const std::size_t header_end = data_line + 32;
    for (std::size_t keep = 0; keep < bytes.size(); ++keep) {
      if (keep > header_end && keep % 5 != 0 && keep + 1 != bytes.size()) continue;
      const fs::path p = t / ("cut" + src.extension().string());
      spit(p, bytes.substr(0, keep));
      try {
        const Frame g = read_frame(p);
        EXPECT_EQ(g.size(), full) << src << " cut at " << keep;
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << src << " cut at " << keep << ": non-cbostm exception " << e.what();
      }
    }
  }
}

// Random byte changes (fixed seed) to small valid files: an Error naming the file or a frame of
// the declared shape, never a crash or another exception type.
TEST(ReadErrors, RandomlyDamagedFilesNeverCrash) {
  TempDir t;
  const Frame f = noisy_frame(5, 4, 0.2, 9);
  write_pcd(t / "c.pcd", f, PcdEncoding::binary_compressed);
  write_pcd(t / "b.pcd", f, PcdEncoding::binary);
  write_pcd(t / "a.pcd", f, PcdEncoding::ascii);
  std::vector<fs::path> sources = {t / "c.pcd", t / "b.pcd", t / "a.pcd"};
  const fs::path ext = external_data();
  if (!ext.empty()) {
    sources.push_back(ext / "pcl-test-kinect/cube.ply");
    sources.push_back(ext / "open3d-rgbd-formats/ply_headers/test_sample_custom.ply");
    sources.push_back(ext / "pcl-data-mosd/template_alignment/object_template_0.pcd");
  }
  std::mt19937 rng(1234);
  const std::string replacements = "0123456789 \n-.eE#xyzFUI_abc\x00\xff";
  for (const auto& src : sources) {
    const std::string original = slurp(src);
    for (int trial = 0; trial < 150; ++trial) {
      std::string bytes = original;
      const int changes = 1 + static_cast<int>(rng() % 3);
      for (int c = 0; c < changes; ++c) {
        // Mostly in the header, where the parsing is.
        const std::size_t span = std::min<std::size_t>(bytes.size(), rng() % 4 == 0 ? bytes.size() : 300);
        bytes[rng() % span] = replacements[rng() % replacements.size()];
      }
      const fs::path p = t / ("damaged" + src.extension().string());
      spit(p, bytes);
      try {
        const Frame g = read_frame(p);
        EXPECT_EQ(g.size(), std::size_t{g.width} * g.height) << src << " trial " << trial;
      } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << src << " trial " << trial << ": non-cbostm exception " << e.what();
      }
    }
  }
}

TEST(ReadErrors, CorruptCompressedPayloadIsRefused) {
  TempDir t;
  write_pcd(t / "c.pcd", noisy_frame(64, 48, 0.05, 5), PcdEncoding::binary_compressed);
  std::string bytes = slurp(t / "c.pcd");
  const std::size_t body = bytes.find("DATA binary_compressed\n") + 23 + 8;
  for (std::size_t i = body; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xff);
  spit(t / "c.pcd", bytes);
  EXPECT_HAS(error_of(t / "c.pcd"), "data: the LZF-compressed data is corrupt");
  // A size header that does not match POINTS x point size.
  bytes = slurp(t / "c.pcd");
  std::uint32_t wrong = 12345;
  std::memcpy(bytes.data() + body - 4, &wrong, 4);
  spit(t / "c.pcd", bytes);
  EXPECT_HAS(error_of(t / "c.pcd"), "header says 12345 uncompressed bytes");
  // A huge cloud claimed by a tiny file: refused before anything is allocated.
  spit(t / "big.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 300000000\nHEIGHT 1\n"
                      "POINTS 300000000\nDATA binary_compressed\n" +
                          std::string("\x10\x00\x00\x00\x00\xa4\x93\xd6", 8) + std::string(16, '\0'));
  EXPECT_HAS(error_of(t / "big.pcd"), "POINTS: 300000000 points is more than the limit of 20000000 points");
}

TEST(ReadErrors, AsciiDataMistakes) {
  TempDir t;
  spit(t / "short.pcd", pcd("WIDTH 2\nHEIGHT 1\n", "POINTS 2\nDATA ascii\n", "1 2 3\n4 5\n"));
  EXPECT_HAS(error_of(t / "short.pcd"), "data: line 13: 2 values, expected 3");
  spit(t / "word.pcd", pcd("WIDTH 1\nHEIGHT 1\n", "POINTS 1\nDATA ascii\n", "1 two 3\n"));
  EXPECT_HAS(error_of(t / "word.pcd"), "data: line 12: y value 'two' is not a number");
}

TEST(ReadErrors, PlyMistakes) {
  TempDir t;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n";
  spit(t / "noz.ply", head + "end_header\n1 2\n3 4\n");
  EXPECT_HAS(error_of(t / "noz.ply"), "no x/y/z fields (missing: z)");
  spit(t / "zero.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                       "property float z\nend_header\n");
  EXPECT_HAS(error_of(t / "zero.ply"), "no vertices");
  spit(t / "intx.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nproperty float y\n"
                       "property float z\nend_header\n1 2 3\n");
  EXPECT_HAS(error_of(t / "intx.ply"), "vertex property 'x' is int");
  spit(t / "fewer.ply", head + "property float z\nend_header\n1 2 3\n");
  EXPECT_HAS(error_of(t / "fewer.ply"), "fewer.ply");
  spit(t / "huge.ply", "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                       "property float z\nend_header\n1 2 3\n");
  EXPECT_HAS(error_of(t / "huge.ply"), "4000000000 vertices cannot fit");
  spit(t / "noend.ply", head + "property float z\n1 2 3\n");
  EXPECT_HAS(error_of(t / "noend.ply"), "header line 7: unknown keyword '1'");
}

TEST(ReadSpecial, NanAndInfPointsBecomeNanAndKeepTheShape) {
  TempDir t;
  spit(t / "nan.pcd", pcd("WIDTH 2\nHEIGHT 2\n", "POINTS 4\nDATA ascii\n",
                          "1 2 3\nnan nan nan\ninf 1 1\n1 -inf 2\n"));
  const Frame f = read_frame(t / "nan.pcd");
  EXPECT_EQ(f.width, 2u);
  EXPECT_EQ(f.height, 2u);
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f.points[0], Eigen::Vector3f(1, 2, 3));
  for (int i = 1; i < 4; ++i) EXPECT_TRUE(f.points[i].array().isNaN().all()) << i;

  // The same in binary, with Inf and a NaN only in z.
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float raw[12] = {1, 2, 3, inf, 0, 0, 0, -inf, 0, 4, 5, nan};
  spit(t / "inf.pcd", pcd("WIDTH 2\nHEIGHT 2\n", "POINTS 4\nDATA binary\n",
                          std::string(reinterpret_cast<const char*>(raw), sizeof raw)));
  const Frame g = read_frame(t / "inf.pcd");
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g.points[0], Eigen::Vector3f(1, 2, 3));
  for (int i = 1; i < 4; ++i) EXPECT_TRUE(g.points[i].array().isNaN().all()) << i;
}

TEST(ReadSpecial, EmptyCloudReadsAsEmptyFrame) {
  TempDir t;
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    const fs::path p = t / (std::string("empty_") + data + ".pcd");
    spit(p, pcd("WIDTH 0\nHEIGHT 1\n", std::string("POINTS 0\nDATA ") + data + "\n", ""));
    const Frame f = read_frame(p);
    EXPECT_EQ(f.size(), 0u) << data;
    EXPECT_EQ(f.width, 0u) << data;
    EXPECT_EQ(f.height, 1u) << data;
  }
}

TEST(ReadSpecial, DoubleCoordinatesPaddingAndBigEndianPly) {
  TempDir t;
  // FIELDS rgb x _ y z with x/y/z as F 8 and a 3-byte padding field, binary.
  std::string body;
  const auto put = [&](const auto& v) { body.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (int i = 0; i < 3; ++i) {
    put(std::uint32_t{0xffffffu});
    put(0.1 * i + 1e-12);
    body.append(3, 'p');
    put(-2.5 * i);
    put(i == 1 ? 1e300 : 0.5 * i);  // 1e300 is too large for float: NaN with the rest of its point
  }
  spit(t / "d.pcd", "VERSION 0.7\nFIELDS rgb x _ y z\nSIZE 4 8 1 8 8\nTYPE U F U F F\nCOUNT 1 1 3 1 1\nWIDTH 3\n"
                    "HEIGHT 1\nPOINTS 3\nDATA binary\n" + body);
  const Frame f = read_frame(t / "d.pcd");
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.points[0], Eigen::Vector3f(static_cast<float>(1e-12), 0.0f, 0.0f));
  EXPECT_TRUE(f.points[1].array().isNaN().all());
  EXPECT_EQ(f.points[2], Eigen::Vector3f(static_cast<float>(0.2 + 1e-12), -5.0f, 1.0f));

  std::string ascii = "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n"
                      "0.30000000000000004 -1 1e-3\n";
  spit(t / "d_ascii.pcd", ascii);
  EXPECT_EQ(read_frame(t / "d_ascii.pcd").points.at(0), Eigen::Vector3f(0.3f, -1.0f, 0.001f));

  // binary_big_endian PLY with double x y z.
  std::string ply = "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                    "property double z\nproperty uchar flag\nend_header\n";
  for (const double v : {1.5, -2.0, 3.25, 4.0, 5.0, -6.5}) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    for (int i = 7; i >= 0; --i) ply.push_back(static_cast<char>(b[i]));
    if (v == 3.25 || v == -6.5) ply.push_back('\x01');
  }
  spit(t / "be.ply", ply);
  const Frame g = read_frame(t / "be.ply");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g.points[0], Eigen::Vector3f(1.5f, -2.0f, 3.25f));
  EXPECT_EQ(g.points[1], Eigen::Vector3f(4.0f, 5.0f, -6.5f));
}

}  // namespace
}  // namespace cbostm::test
