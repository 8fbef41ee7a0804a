#include <cbostm/core/intrinsics_estimate.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cbostm {
namespace {

constexpr std::size_t kMinSamples = 50;
// A driver's own points sit within float rounding (~1e-4 px) of its camera; half a pixel leaves the
// window's one-pixel margin (project_area) room for the fit's own error between the samples.
constexpr double kMaxResidualPx = 0.5;

struct Sample {
  double a, u;  // ray slope (x / z or y / z) and the pixel coordinate it was found at
};

// Slope and offset of u = f a + c by least squares, or nullopt when the samples do not fix them
// or any of them is more than kMaxResidualPx off the line.
struct Line {
  double f, c;
};
std::optional<Line> fit_line(const std::vector<Sample>& s) {
  const auto n = static_cast<double>(s.size());
  double mean_a = 0, mean_u = 0;
  for (const Sample& p : s) {
    mean_a += p.a;
    mean_u += p.u;
  }
  mean_a /= n;
  mean_u /= n;
  double saa = 0, sau = 0;
  for (const Sample& p : s) {
    saa += (p.a - mean_a) * (p.a - mean_a);
    sau += (p.a - mean_a) * (p.u - mean_u);
  }
  if (!(saa > 1e-12 * n)) return std::nullopt;  // every sample on one ray: no slope
  const Line line{sau / saa, mean_u - sau / saa * mean_a};
  if (!(line.f > 0.0) || !std::isfinite(line.c)) return std::nullopt;
  for (const Sample& p : s)
    if (!(std::abs(line.f * p.a + line.c - p.u) <= kMaxResidualPx)) return std::nullopt;
  return line;
}

// The valid points of a cols x rows grid of pixels spread evenly over the frame.
void sample_grid(const FrameView& frame, std::uint32_t cols, std::uint32_t rows, std::vector<Sample>& su,
                 std::vector<Sample>& sv) {
  su.clear();
  sv.clear();
  cols = std::min(cols, frame.width());
  rows = std::min(rows, frame.height());
  const std::size_t step = frame.layout().point_step;
  for (std::uint32_t j = 0; j < rows; ++j) {
    const auto v = static_cast<std::uint32_t>((2ULL * j + 1) * frame.height() / (2ULL * rows));
    const std::byte* row = frame.row(v);
    for (std::uint32_t i = 0; i < cols; ++i) {
      const auto u = static_cast<std::uint32_t>((2ULL * i + 1) * frame.width() / (2ULL * cols));
      const Eigen::Vector3f p = frame.at(row + u * step);
      if (!p.allFinite() || !(p.z() > 0.0F)) continue;
      su.push_back({static_cast<double>(p.x()) / p.z(), static_cast<double>(u)});
      sv.push_back({static_cast<double>(p.y()) / p.z(), static_cast<double>(v)});
    }
  }
}

}  // namespace

std::optional<PinholeIntrinsics> estimate_intrinsics(const FrameView& frame) {
  if (!frame.organised() || frame.width() < 2) return std::nullopt;
  std::vector<Sample> su, sv;
  su.reserve(160 * 120);
  sv.reserve(160 * 120);
  sample_grid(frame, 40, 30, su, sv);
  if (su.size() < kMinSamples) sample_grid(frame, 160, 120, su, sv);  // mostly NaN: look closer
  if (su.size() < kMinSamples) return std::nullopt;
  const auto x = fit_line(su);
  if (!x) return std::nullopt;
  const auto y = fit_line(sv);
  if (!y) return std::nullopt;
  return PinholeIntrinsics{frame.width(), frame.height(), x->f, y->f, x->c, y->c};
}

}  // namespace cbostm
