// The hostile inputs of issue 14, made here at run time: each one crashed, aborted or exhausted
// memory before the readers were hardened, and each must now give a clean frame or one
// cbostm::Error naming the file and the line or field, in bounded memory and time.
#include <cbostm/core/error.hpp>
#include <cbostm/io/frame_io.hpp>

#include "io_test_util.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace cbostm::test {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

std::string error_of(const fs::path& p, const ReadLimits& limits = {}) {
  try {
    const Frame f = read_frame(p, limits);
    ADD_FAILURE() << p << " was read (" << f.size() << " points)";
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

// Peak resident memory of this process so far, in MB.
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

ReadLimits no_limits() {
  ReadLimits l;
  const auto most = std::numeric_limits<std::uint64_t>::max();
  l.max_points = l.max_data_bytes = l.max_header_bytes = l.max_header_lines = l.max_fields = most;
  return l;
}

std::string repeated(const std::string& word, std::size_t n) {
  std::string s;
  s.reserve(word.size() * n);
  for (std::size_t i = 0; i < n; ++i) s += word;
  return s;
}

// POINTS 2^31 of 2^33 bytes each: the product wraps to 0 in 64 bits, so a size check on the
// product passed and the reader walked 2^31 points of an empty buffer.
std::string wrapping_header() {
  std::string fields = "FIELDS x y z", size = "SIZE 4 4 4", type = "TYPE F F F", count = "COUNT 1 1 1";
  const auto pad = [&](unsigned bytes, unsigned n) {
    fields += " _";
    size += ' ';
    size += std::to_string(bytes);
    type += " U";
    count += ' ';
    count += std::to_string(n);
  };
  std::uint64_t left = (std::uint64_t{1} << 33) - 12;
  while (left >= 8'000'000) pad(8, 1'000'000), left -= 8'000'000;
  while (left >= 4'000'000) pad(4, 1'000'000), left -= 4'000'000;
  pad(4, static_cast<unsigned>(left / 4));
  return "VERSION 0.7\n" + fields + "\n" + size + "\n" + type + "\n" + count +
         "\nWIDTH 2147483648\nHEIGHT 1\nPOINTS 2147483648\nDATA binary\n" + std::string(64, '\0');
}

TEST(ReadHostile, PointsTimesPointSizeThatWrapsIsRefused) {
  TempDir t;
  spit(t / "wrap.pcd", wrapping_header());
  // Default limits: refused for its number of fields, at the FIELDS line.
  EXPECT_HAS(error_of(t / "wrap.pcd"), "wrap.pcd: header line 2: FIELDS: 1078 fields is more than the limit of 1000");
  // With every limit lifted, the overflow-checked product refuses it.
  const std::string e = error_of(t / "wrap.pcd", no_limits());
  EXPECT_HAS(e, "header line 8: POINTS: 2147483648 points of 8589934592 bytes (more than 2^64 bytes) is more than");
}

TEST(ReadHostile, QuarterMillionPaddingFieldsWithHugeCounts) {
  TempDir t;
  const std::size_t n = 275'000;
  const std::string head = "VERSION 0.7\nFIELDS x y z" + repeated(" _", n) + "\nSIZE 4 4 4" + repeated(" 8", n) +
                           "\nTYPE F F F" + repeated(" U", n) + "\nCOUNT 1 1 1" + repeated(" 1000000", n) +
                           "\nWIDTH 4294967295\nHEIGHT 1\nPOINTS 4294967295\nDATA binary\n";
  spit(t / "fields.pcd", head + std::string(16, '\0'));
  EXPECT_HAS(error_of(t / "fields.pcd"), "FIELDS: 275003 fields is more than the limit of 1000 fields");
  EXPECT_HAS(error_of(t / "fields.pcd", no_limits()),
             "POINTS: 4294967295 points of 2200000000012 bytes (more than 2^64");
}

// A first value that looks like a header keyword made PCL's ascii reader parse it as a header
// line again (SIGSEGV, use-after-free, double free, or gigabytes). Fields we do not read are not
// interpreted, so these read as what they are.
TEST(ReadHostile, AsciiValuesThatLookLikeHeaderKeywords) {
  TempDir t;
  const std::string head = "VERSION 0.7\nFIELDS label x y z\nSIZE 4 4 4 4\nTYPE U F F F\nCOUNT 1 1 1 1\n"
                           "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n";
  for (const char* word : {"COLUMNS", "FIELDS", "DATA", "POINTS", "WIDTH", "SIZE", "COUNT", "VERSION"}) {
    SCOPED_TRACE(word);
    spit(t / "kw.pcd", head + word + " 1 2 3\n" + word + " 4 5 6\n");
    const Frame f = read_frame(t / "kw.pcd");
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f.points[0], Eigen::Vector3f(1, 2, 3));
    EXPECT_EQ(f.points[1], Eigen::Vector3f(4, 5, 6));
  }
  // In x it is not a number, said with its line.
  spit(t / "x.pcd", head + "1 COLUMNS 2 3\n1 4 5 6\n");
  EXPECT_HAS(error_of(t / "x.pcd"), "x.pcd: data: line 11: x value 'COLUMNS' is not a number");
  // PCL took this first line for "POINTS 900000000" and allocated 14 GB; it is a point.
  spit(t / "huge.pcd", head + "POINTS 900000000 2 3\n1 4 5 6\n");
  const Frame g = read_frame(t / "huge.pcd");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g.points[0], Eigen::Vector3f(9e8f, 2, 3));
  // A header-like data line with a huge POINTS is only a short line.
  spit(t / "points.pcd", head + "POINTS 999999999999\n");
  EXPECT_HAS(error_of(t / "points.pcd"), "data: line 11: 2 values, expected 4");
}

// PCL's PLY reader asserted on a vertex list property with two or more entries and on a uchar
// property after blue (SIGABRT at ply_io.cpp:329 and :298 in PCL 1.13); both are valid PLY.
TEST(ReadHostile, PlyVertexListsAndColoursInAnyOrder) {
  TempDir t;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                           "property float z\n";
  spit(t / "int_list.ply", head + "property list uchar int extra\nend_header\n1 2 3 2 5 6\n4 5 6 3 1 2 3\n");
  spit(t / "blue.ply", head + "property uchar blue\nproperty uchar quality\nend_header\n1 2 3 30 40\n4 5 6 31 41\n");
  for (const char* name : {"int_list.ply", "blue.ply"}) {
    const Frame g = read_frame(t / name);
    ASSERT_EQ(g.size(), 2u) << name;
    EXPECT_EQ(g.points[0], Eigen::Vector3f(1, 2, 3)) << name;
    EXPECT_EQ(g.points[1], Eigen::Vector3f(4, 5, 6)) << name;
  }
  spit(t / "list.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty list uchar float extra\n"
                       "property float y\nproperty float z\nend_header\n1 2 0.5 0.25 2 3\n4 3 1 2 3 5 6\n");
  Frame f = read_frame(t / "list.ply");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(f.points[1], Eigen::Vector3f(4, 5, 6));

  std::string bin = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "element vertex 2\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "property uchar quality\nproperty float x\nproperty float y\nproperty float z\n"
                    "property list int short pair\nend_header\n";
  const auto put = [&](const auto& v) { bin.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(std::uint8_t{3}), put(0), put(1), put(0);
  for (int i = 0; i < 2; ++i) {
    bin.append("\x01\x02\x03\x04", 4);
    put(1.5f * i), put(-2.0f), put(0.25f + i);
    put(std::int32_t{2}), put(std::int16_t{7}), put(std::int16_t{8});
  }
  spit(t / "colour.ply", bin);
  f = read_frame(t / "colour.ply");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.points[0], Eigen::Vector3f(0, -2, 0.25f));
  EXPECT_EQ(f.points[1], Eigen::Vector3f(1.5f, -2, 1.25f));

  // A list count running past the file is truncation, not a read out of bounds.
  spit(t / "cut.ply", bin.substr(0, bin.size() - 3));
  EXPECT_HAS(error_of(t / "cut.ply"), "cut.ply: data: the file ends in element 'vertex' item 1 of 2");
  spit(t / "shortlist.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nproperty list uchar int l\nend_header\n1 2 3 9 1 2\n");
  EXPECT_HAS(error_of(t / "shortlist.ply"),
             "line 9: element 'vertex' item 0: list 'l' has 2 entries, fewer than its count 9");
}

TEST(ReadHostile, LzfBombsAreRefusedBeforeAllocating) {
  TempDir t;
  const double before = peak_rss_mb();
  const auto compressed_pcd = [](std::uint64_t points, std::uint32_t packed, std::size_t body) {
    std::string s = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH " + std::to_string(points) +
                    "\nHEIGHT 1\nPOINTS " + std::to_string(points) + "\nDATA binary_compressed\n";
    const auto raw = static_cast<std::uint32_t>(points * 12);
    s.append(reinterpret_cast<const char*>(&packed), 4);
    s.append(reinterpret_cast<const char*>(&raw), 4);
    return s + std::string(body, '\x1f');
  };
  // 13.6 MB claiming 100 M points: beyond the default point limit.
  spit(t / "bomb.pcd", compressed_pcd(100'000'000, 13'600'000, 13'600'000));
  EXPECT_HAS(error_of(t / "bomb.pcd"), "bomb.pcd: header line 7: POINTS: 100000000 points is more than the limit of "
                                       "20000000 points (raise ReadLimits::max_points or CBOSTM_READ_MAX_POINTS)");
  // Within a raised limit, 13.6 KB cannot expand to 1.2 GB (LZF reaches 88:1 at most).
  ReadLimits raised;
  raised.max_points = 200'000'000;
  raised.max_data_bytes = 4'000'000'000;
  spit(t / "dense.pcd", compressed_pcd(100'000'000, 13'600, 13'600));
  EXPECT_HAS(error_of(t / "dense.pcd", raised), "13600 compressed bytes for 1200000000 uncompressed (corrupt header: "
                                                "LZF expands at most 88:1)");
  // A sparse 2 GB file claiming many points: refused from its header, in well under a second.
  spit(t / "sparse.pcd", compressed_pcd(300'000'000, 2'000'000'000, 0));
  fs::resize_file(t / "sparse.pcd", 2'000'000'100);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_HAS(error_of(t / "sparse.pcd"), "POINTS: 300000000 points is more than the limit");
  ReadLimits many;
  many.max_points = 400'000'000;
  EXPECT_HAS(error_of(t / "sparse.pcd", many), "POINTS: 300000000 points of 12 bytes (3600000000 bytes) is more than "
                                               "the limit of 1073741824 bytes of data");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_LT(peak_rss_mb() - before, 64.0);
}

TEST(ReadHostile, LimitsCanBeRaisedOrLoweredThroughTheEnvironment) {
  TempDir t;
  spit(t / "three.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
                        "1 2 3\n4 5 6\n7 8 9\n");
  // read_frame(path) takes its limits from the environment at each call.
  const auto error_with_env = [&](const char* value) {
    ::setenv("CBOSTM_READ_MAX_POINTS", value, 1);
    try {
      (void)read_frame(t / "three.pcd");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  EXPECT_HAS(error_with_env("2"), "POINTS: 3 points is more than the limit of 2 points");
  EXPECT_HAS(error_with_env("lots"), "environment CBOSTM_READ_MAX_POINTS: 'lots' is not a positive integer");
  ::unsetenv("CBOSTM_READ_MAX_POINTS");
  EXPECT_EQ(read_frame(t / "three.pcd").size(), 3u);
  // Header limits: lines and bytes.
  ReadLimits small;
  small.max_header_lines = 4;
  EXPECT_HAS(error_of(t / "three.pcd", small),
             "header line 5: header: no DATA line yet: more than the limit of 4 header lines");
  small = {};
  small.max_header_bytes = 40;
  EXPECT_HAS(error_of(t / "three.pcd", small), "the header is more than the limit of 40 header bytes");
  small = {};
  small.max_data_bytes = 8;
  EXPECT_HAS(error_of(t / "three.pcd", small), "data: the first 8 bytes of ascii data hold only 1 of POINTS 3");
}

// Messages stay on one line and short, whatever the file name or the value holds.
TEST(ReadHostile, MessagesEscapeAndCutWhatTheyQuote) {
  TempDir t;
  spit(t / "long.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA " +
                           std::string(500'000, 'z') + "\n");
  std::string e = error_of(t / "long.pcd");
  EXPECT_HAS(e, "DATA: unknown encoding 'zzzzzzzz");
  EXPECT_HAS(e, "zzz...' (expected ascii");
  EXPECT_LT(e.size(), 400u);
  spit(t / "long.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty " + std::string(300'000, 'q') + " x\n");
  e = error_of(t / "long.ply");
  EXPECT_HAS(e, "header line 4: property: unknown type 'qqq");
  EXPECT_LT(e.size(), 400u);

  const fs::path odd = t / "new\nline\xff.pcd";
  spit(odd, "hello\n");
  e = error_of(odd);
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_HAS(e, "new\\nline\\xff.pcd: header line 1: hello: unknown header key");

  try {
    (void)read_frame_from_bytes("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n1 \x80\x81 3\n",
                                "memory\t.ply");
    ADD_FAILURE() << "read a non-number";
  } catch (const Error& err) {
    EXPECT_HAS(std::string(err.what()),
               "memory\\t.ply: data: line 8: element 'vertex' item 0: y value '\\x80\\x81' is not a number");
  }
}

TEST(ReadHostile, BytesInMemoryReadLikeTheFile) {
  const fs::path root = external_data();
  if (root.empty()) GTEST_SKIP() << "no external data";
  for (const char* rel : {"pcl-test-kinect/bun0.pcd", "pcl-test-kinect/office1.pcd",
                          "pcl-test-kinect/kiwi_qvga/inputCloud0.pcd", "open3d-rgbd-formats/ply_headers/color.ply"}) {
    const fs::path p = root / rel;
    const Frame a = read_frame(p);
    const Frame b = read_frame_from_bytes(slurp(p), p);
    ASSERT_EQ(a.size(), b.size()) << rel;
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(b.source, p.string());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(same_point(a.points[i], b.points[i])) << rel << " " << i;
    EXPECT_EQ(a.normals.size(), b.normals.size());
  }
}

}  // namespace
}  // namespace cbostm::test
