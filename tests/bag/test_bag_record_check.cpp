// The record framing check over a file and over the same bytes in memory (fuzz_bag_messages fuzzes
// the latter): the same answer, word for word, for fuzz_bag's seed and regression bags and for
// every cut of a good one (a cut inside a record, at a record's end, mid-length).
#include "bag/bag_record_check.hpp"

#include "error_of.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace cbostm::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_same(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  const std::string from_file = error_of([&] { bag::check_bag_records(path, "x.bag"); });
  const std::string from_bytes = error_of([&] { bag::check_bag_record_bytes(bytes.data(), bytes.size(), "x.bag"); });
  EXPECT_EQ(from_file, from_bytes) << path;
}

TEST(BagRecordCheck, BytesAndFileGiveTheSameAnswer) {
  const fs::path fuzz = fs::path(CBOSTM_SOURCE_DIR) / "tests" / "fuzz";
  int bags = 0;
  for (const char* folder : {"corpus/bag", "regressions/bag"})
    for (const auto& e : fs::directory_iterator(fuzz / folder)) {
      if (e.path().extension() != ".bag") continue;
      expect_same(e.path(), bytes_of(e.path()));
      ++bags;
    }
  EXPECT_EQ(bags, 6);
  EXPECT_EQ(error_of([] { bag::check_bag_record_bytes(nullptr, 0, "x.bag"); }).find("x.bag: not a readable ROS bag"), 0u);
}

TEST(BagRecordCheck, CutBagsGiveTheSameAnswer) {
  const TempDir dir;
  const auto whole = bytes_of(fs::path(CBOSTM_SOURCE_DIR) / "tests/fuzz/corpus/bag/cloud_tf.bag");
  for (std::size_t size = 0; size < whole.size(); size += size < 64 ? 1 : 97) {
    const std::vector<std::uint8_t> cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(size));
    const fs::path path = dir / "cut.bag";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(cut.data()),
                                                static_cast<std::streamsize>(cut.size()));
    expect_same(path, cut);
  }
}

}  // namespace
}  // namespace cbostm::test
