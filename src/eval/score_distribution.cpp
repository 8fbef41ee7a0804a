// The picture that tells whether a reject threshold is sane: each test frame's best score as a dot,
// one row per true label, right (green) or wrong (red), with the threshold in force marked.
#include <cbostm/eval/report.hpp>

#include "eval/svg.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace cbostm {

std::string score_distribution_svg(const std::string& model, const std::vector<std::string>& labels,
                                   const std::vector<Prediction>& predictions) {
  std::map<std::string, std::vector<const Prediction*>> rows;
  double lowest = 1.0;
  for (const Prediction& p : predictions) {
    if (p.model != model || !std::isfinite(p.score)) continue;
    rows[p.truth].push_back(&p);
    lowest = std::min(lowest, p.score);
    if (std::isfinite(p.threshold)) lowest = std::min(lowest, p.threshold);
  }
  // The axis starts just below the lowest score or threshold (at a multiple of 0.05).
  const double lo = std::max(0.0, std::floor(lowest * 20 - 1) / 20);
  constexpr double left = 150, right = 30, top = 70, row_h = 34, plot_w = 520;
  const double height = top + row_h * std::max<std::size_t>(1, labels.size()) + 56;
  const std::string title = model + ": best score per frame, by true label";
  eval::Svg svg(left + plot_w + right, height, title);
  svg.text((left + plot_w + right) / 2, 24, title, 16, "middle", "font-weight=\"bold\" fill=\"#222222\"");
  svg.rect(left, 38, 10, 10, "#009E73");
  svg.text(left + 14, 47, "read right", 12, "start", "fill=\"#222222\"");
  svg.rect(left + 100, 38, 10, 10, "#D55E00");
  svg.text(left + 114, 47, "read wrong", 12, "start", "fill=\"#222222\"");
  svg.line(left + 210, 43, left + 230, 43, "#222222", 2, "stroke-dasharray=\"4 3\"");
  svg.text(left + 236, 47, "reject threshold in force (median of the row)", 12, "start", "fill=\"#222222\"");

  auto x_of = [&](double score) { return left + plot_w * (std::clamp(score, lo, 1.0) - lo) / (1.0 - lo); };
  const double axis_y = top + row_h * static_cast<double>(labels.size());
  const double step = (1.0 - lo) > 0.5 ? 0.1 : (1.0 - lo) > 0.2 ? 0.05 : 0.02;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= 1.0 + 1e-9; t += step) {
    svg.line(x_of(t), top, x_of(t), axis_y, "#e4e4e4", 1);
    svg.text(x_of(t), axis_y + 16, fmt::format("{:.2f}", t), 11, "middle", "fill=\"#444444\"");
  }
  svg.text(left + plot_w / 2, axis_y + 36, lo > 0 ? fmt::format("score (axis from {:.2f})", lo) : "score", 13, "middle",
           "fill=\"#222222\"");
  for (std::size_t r = 0; r < labels.size(); ++r) {
    const double cy = top + row_h * (static_cast<double>(r) + 0.5);
    const auto it = rows.find(labels[r]);
    const std::size_t n = it == rows.end() ? 0 : it->second.size();
    svg.text(left - 10, cy + 4, fmt::format("{} ({})", labels[r], n), 13, "end", "fill=\"#222222\"");
    svg.line(left, cy, left + plot_w, cy, "#f0f0f0", 1);
    if (n == 0) continue;
    std::vector<double> thresholds;
    for (std::size_t i = 0; i < n; ++i) {
      const Prediction& p = *it->second[i];
      if (std::isfinite(p.threshold)) thresholds.push_back(p.threshold);
      const bool right = p.predicted == p.truth;
      // A small vertical spread (by order) so that equal scores stay countable.
      const double dy = (static_cast<double>(i % 7) - 3.0) * 3.0;
      svg.raw(fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\" fill-opacity=\"0.7\"><title>{}: {} read as {}, "
                          "score {:.3f}</title></circle>",
                          x_of(p.score), cy + dy, right ? "#009E73" : "#D55E00", eval::xml_escape(p.file),
                          eval::xml_escape(p.truth), eval::xml_escape(p.predicted), p.score));
    }
    if (!thresholds.empty()) {
      std::nth_element(thresholds.begin(), thresholds.begin() + static_cast<std::ptrdiff_t>(thresholds.size() / 2), thresholds.end());
      const double t = thresholds[thresholds.size() / 2];
      if (t > 0) svg.line(x_of(t), cy - row_h / 2 + 3, x_of(t), cy + row_h / 2 - 3, "#222222", 2, "stroke-dasharray=\"4 3\"");
    }
  }
  svg.line(left, axis_y, left + plot_w, axis_y, "#444444", 1);
  return svg.str();
}

}  // namespace cbostm
