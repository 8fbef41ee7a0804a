#include "io_test_util.hpp"

#include <pcl/io/lzf.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace cbostm::test {

TempDir::TempDir() {
  static int counter = 0;
  path_ = fs::temp_directory_path() / ("cbostm_io_test_" + std::to_string(::getpid()) + "_" +
                                       std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(path_, ec);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

fs::path external_data() {
  const fs::path p = CBOSTM_EXTERNAL_DATA;
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : fs::path();
}

std::string expected_refusal(const fs::path& p) {
  if (p.parent_path().filename() != "pcl-test-io-fixtures") return {};
  if (p.filename() == "all_types.pcd") return "FIELDS: no x/y/z fields (missing: x y z";
  if (p.filename() == "invalid_height_ascii.pcd") return "HEIGHT: 'a' is not a non-negative integer";
  return {};
}

Frame noisy_frame(std::uint32_t w, std::uint32_t h, double nan_fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.003f);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Frame f;
  f.width = w;
  f.height = h;
  f.points.resize(std::size_t{w} * h);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::uint32_t r = 0; r < h; ++r) {
    for (std::uint32_t c = 0; c < w; ++c) {
      const float z = 2.0f + 0.001f * static_cast<float>(r) + noise(rng);
      const float x = (static_cast<float>(c) - 319.5f) / 525.0f * z;
      const float y = (static_cast<float>(r) - 239.5f) / 525.0f * z;
      f.points[std::size_t{r} * w + c] = u(rng) < nan_fraction ? Eigen::Vector3f(nan, nan, nan)
                                                                : Eigen::Vector3f(x, y, z);
    }
  }
  f.W_T_S = Eigen::Isometry3d::Identity();
  f.W_T_S.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(-1.2, Eigen::Vector3d(1, 2, 3).normalized()))
                         .toRotationMatrix();
  f.W_T_S.translation() = Eigen::Vector3d(1.25, -0.5, 1.4);
  return f;
}

namespace {

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> t;
  for (std::string s; ss >> s;) t.push_back(s);
  return t;
}

float as_float(const unsigned char* p, unsigned size) {
  if (size == 8) {
    double d;
    std::memcpy(&d, p, 8);
    return static_cast<float>(d);
  }
  float f;
  std::memcpy(&f, p, 4);
  return f;
}

void nan_if_not_finite(Eigen::Vector3f& p) {
  if (!p.allFinite()) p.setConstant(std::numeric_limits<float>::quiet_NaN());
}

}  // namespace

Decoded decode_pcd_independently(const fs::path& p) {
  const std::string bytes = slurp(p);
  std::vector<std::string> names;
  std::vector<unsigned> sizes, counts;
  std::string data;
  std::size_t pos = 0;
  std::uint64_t n = 0;
  Decoded d;
  while (data.empty()) {
    const std::size_t nl = bytes.find('\n', pos);
    const auto t = tokens(bytes.substr(pos, nl - pos));
    pos = nl + 1;
    if (t.empty()) continue;
    if (t[0] == "FIELDS") names.assign(t.begin() + 1, t.end());
    if (t[0] == "SIZE") for (std::size_t i = 1; i < t.size(); ++i) sizes.push_back(std::stoul(t[i]));
    if (t[0] == "COUNT") for (std::size_t i = 1; i < t.size(); ++i) counts.push_back(std::stoul(t[i]));
    if (t[0] == "WIDTH") d.width = static_cast<std::uint32_t>(std::stoul(t[1]));
    if (t[0] == "HEIGHT") d.height = static_cast<std::uint32_t>(std::stoul(t[1]));
    if (t[0] == "POINTS") n = std::stoull(t[1]);
    if (t[0] == "DATA") data = t[1];
  }
  if (counts.empty()) counts.assign(names.size(), 1);
  // PCD v0.5 may leave out WIDTH (then WIDTH = POINTS) and HEIGHT (then 1).
  if (d.width == 0 && n > 0) d.width = static_cast<std::uint32_t>(n);
  if (d.height == 0) d.height = 1;
  std::size_t ix = 0, iy = 0, iz = 0, step = 0, col = 0;
  std::vector<std::size_t> offset, column;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "x") ix = i;
    if (names[i] == "y") iy = i;
    if (names[i] == "z") iz = i;
    offset.push_back(step);
    column.push_back(col);
    step += std::size_t{sizes[i]} * counts[i];
    col += counts[i];
  }
  d.points.resize(n);
  if (data == "ascii") {
    std::istringstream in(bytes.substr(pos));
    std::size_t i = 0;
    for (std::string line; i < n && std::getline(in, line);) {
      const auto t = tokens(line);
      if (t.empty()) continue;
      d.points[i] = Eigen::Vector3f(std::strtof(t.at(column[ix]).c_str(), nullptr),
                                    std::strtof(t.at(column[iy]).c_str(), nullptr),
                                    std::strtof(t.at(column[iz]).c_str(), nullptr));
      nan_if_not_finite(d.points[i]);
      ++i;
    }
    if (i != n) throw std::runtime_error("short ascii data in " + p.string());
    return d;
  }
  std::vector<unsigned char> raw;
  const auto* body = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
  bool planar = false;
  if (data == "binary") {
    raw.assign(body, body + n * step);
  } else {
    std::uint32_t csize, usize;
    std::memcpy(&csize, body, 4);
    std::memcpy(&usize, body + 4, 4);
    raw.resize(usize);
    if (pcl::lzfDecompress(body + 8, csize, raw.data(), usize) != usize) {
      throw std::runtime_error("lzf failed on " + p.string());
    }
    planar = true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Planar (compressed) layout: each field's values for all points, one field after another.
    const auto at = [&](std::size_t f) {
      return planar ? raw.data() + offset[f] * n + i * sizes[f] : raw.data() + i * step + offset[f];
    };
    d.points[i] = Eigen::Vector3f(as_float(at(ix), sizes[ix]), as_float(at(iy), sizes[iy]),
                                  as_float(at(iz), sizes[iz]));
    nan_if_not_finite(d.points[i]);
  }
  return d;
}

std::size_t count_nan(const std::vector<Eigen::Vector3f>& pts) {
  std::size_t k = 0;
  for (const auto& p : pts) k += p.hasNaN() ? 1 : 0;
  return k;
}

bool same_point(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  if (a.array().isNaN().all() && b.array().isNaN().all()) return true;
  return std::memcmp(a.data(), b.data(), sizeof(float) * 3) == 0;
}

}  // namespace cbostm::test
