#pragma once
// Helpers for the I/O tests: a scratch directory, whole-file read/write, frames made in code, and
// an independent decoder of simple PCD files (text parsing and pcl::lzfDecompress only, not
// PCL's reader) to check ours against.
#include <cbostm/core/frame.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cbostm::test {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed with everything in it at the end.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

std::string slurp(const fs::path& p);
void spit(const fs::path& p, const std::string& bytes);

// The external data folder, or empty when it is not there.
fs::path external_data();

// For the external files read_frame must refuse (pcl-test-io-fixtures: all_types.pcd has no
// x/y/z, invalid_height_ascii.pcd has "HEIGHT a", which PCL refuses too), a part of the message
// expected; empty for every file that must read.
std::string expected_refusal(const fs::path& p);

// An organised w x h frame of a wall ~2 m away with noise, about `nan_fraction` NaN points, and a
// non-trivial W_T_S; fixed seed so a failure replays.
Frame noisy_frame(std::uint32_t w, std::uint32_t h, double nan_fraction, unsigned seed);

// x, y, z of every point, decoded without PCL's reader from a PCD whose fields all have COUNT 1
// (any order, any sizes), for ascii, binary and binary_compressed. Non-finite -> NaN x3.
struct Decoded {
  std::uint32_t width = 0, height = 0;
  std::vector<Eigen::Vector3f> points;
};
Decoded decode_pcd_independently(const fs::path& p);

std::size_t count_nan(const std::vector<Eigen::Vector3f>& pts);

// True when both are NaN in all three coordinates or bit-identical.
bool same_point(const Eigen::Vector3f& a, const Eigen::Vector3f& b);

}  // namespace cbostm::test
