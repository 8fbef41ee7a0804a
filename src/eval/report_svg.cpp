// The report's pictures: grouped bars of the four figures (as the dissertation's figure 5.6) and
// the confusion matrix as a heat map shaded by the share of each true row.
#include <cbostm/eval/report.hpp>

#include "eval/svg.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace cbostm {
namespace {

using eval::Svg;

constexpr std::array<const char*, 4> kMetricNames = {"Accuracy", "Precision", "Recall", "F1"};

// One group of four bars per entry of `groups`; values are fractions in [0, 1].
std::string bar_chart(const std::string& title, const std::vector<std::string>& groups,
                      const std::vector<std::array<double, 4>>& values, const std::string& x_title) {
  constexpr double bar_w = 18, bar_gap = 2, group_pad = 26;
  constexpr double group_w = 4 * bar_w + 3 * bar_gap + group_pad;
  constexpr double margin_r = 24, plot_top = 104, plot_h = 260;
  constexpr double label_size = 13, value_size = 10;

  double widest = 0;
  for (const auto& g : groups) widest = std::max(widest, eval::text_width(g, label_size));
  const bool tilt = widest > group_w - 8;  // long names are drawn at an angle so they never overlap
  const double label_h = tilt ? widest * std::sin(35.0 * M_PI / 180.0) + 20 : 22;
  // A long tilted first name reaches left of its group: leave room for it.
  const double first_w = groups.empty() ? 0.0 : eval::text_width(groups.front(), label_size);
  const double margin_l = std::max(72.0, tilt ? first_w * std::cos(35.0 * M_PI / 180.0) - group_w / 2 + 16 : 0.0);

  const double plot_w = std::max(1.0, static_cast<double>(groups.size())) * group_w;
  const double width = std::max(margin_l + plot_w + margin_r, 460.0);
  const double left = margin_l + (width - (margin_l + plot_w + margin_r)) / 2;  // plot centred when narrow
  const double axis_y = plot_top + plot_h;
  const double height = axis_y + label_h + 44;

  Svg svg(width, height, title);
  svg.text(width / 2, 26, title, 16, "middle", "font-weight=\"bold\" fill=\"#222222\"");

  // Legend, centred under the title.
  constexpr double swatch = 12, item_gap = 22;
  double legend_w = 0;
  for (const char* name : kMetricNames) legend_w += swatch + 6 + eval::text_width(name, 12) + item_gap;
  legend_w -= item_gap;
  double lx = (width - legend_w) / 2;
  for (std::size_t k = 0; k < 4; ++k) {
    svg.rect(lx, 44, swatch, swatch, eval::kMetricColours[k]);
    svg.text(lx + swatch + 6, 54.5, kMetricNames[k], 12, "start", "fill=\"#222222\"");
    lx += swatch + 6 + eval::text_width(kMetricNames[k], 12) + item_gap;
  }

  // The percent axis starts a little below the lowest value (at a multiple of 5), so that 93 % and
  // 100 % do not look alike; the axis title says where it starts.
  double lowest = 1.0;
  for (const auto& v : values)
    for (double x : v) lowest = std::min(lowest, std::clamp(x, 0.0, 1.0));
  const int floor_pct = std::max(0, static_cast<int>(std::floor((100 * lowest - 2) / 5)) * 5);
  const int span = 100 - floor_pct;
  const int step = span <= 10 ? 2 : span <= 25 ? 5 : span <= 50 ? 10 : 20;
  auto y_of = [&](double fraction) { return axis_y - plot_h * (100 * fraction - floor_pct) / span; };
  for (int pct = floor_pct; pct <= 100; pct += step) {
    const double y = y_of(pct / 100.0);
    svg.line(left, y, left + plot_w, y, pct == floor_pct ? "#444444" : "#dddddd", 1);
    svg.text(left - 8, y + 4, std::to_string(pct), 12, "end", "fill=\"#444444\"");
  }
  svg.line(left, plot_top, left, axis_y, "#444444", 1);
  svg.text(left - 50, plot_top + plot_h / 2, floor_pct > 0 ? fmt::format("Percent (axis from {} %)", floor_pct) : "Percent (%)",
           13, "middle", "fill=\"#222222\"", -90);

  for (std::size_t g = 0; g < groups.size(); ++g) {
    const double gx = left + g * group_w + group_pad / 2;
    for (std::size_t k = 0; k < 4; ++k) {
      const double v = std::clamp(values[g][k], 0.0, 1.0);
      const double h = axis_y - y_of(v);
      const double x = gx + k * (bar_w + bar_gap);
      svg.rect(x, axis_y - h, bar_w, h, eval::kMetricColours[k], {},
               fmt::format("{}: {} {:.2f}%", groups[g], kMetricNames[k], 100 * values[g][k]));
      // The value, upright above its bar, so bars of equal height can still be read apart.
      svg.text(x + bar_w / 2 + value_size / 3, axis_y - h - 4, fmt::format("{:.1f}", 100 * values[g][k]), value_size,
               "start", "fill=\"#333333\"", -90);
    }
    const double cx = gx + (4 * bar_w + 3 * bar_gap) / 2;
    if (tilt) {
      svg.text(cx + 4, axis_y + 16, groups[g], label_size, "end", "fill=\"#222222\"", -35);
    } else {
      svg.text(cx, axis_y + 18, groups[g], label_size, "middle", "fill=\"#222222\"");
    }
  }
  svg.text(left + plot_w / 2, height - 14, x_title, 13, "middle", "fill=\"#222222\"");
  return svg.str();
}

}  // namespace

std::string metrics_bar_chart_svg(const ModelMetrics& model) {
  std::vector<std::array<double, 4>> values;
  for (const LabelMetrics& l : model.per_label) values.push_back({l.accuracy, l.precision, l.recall, l.f1});
  return bar_chart(model.model + ": results per label", model.labels, values, "Label");
}

std::string summary_bar_chart_svg(const MetricsReport& report) {
  std::vector<std::string> names;
  std::vector<std::array<double, 4>> values;
  for (const ModelMetrics& m : report.models) {
    names.push_back(m.model);
    values.push_back({m.accuracy, m.precision, m.recall, m.f1});
  }
  return bar_chart("Results per model", names, values, "Model");
}

std::string confusion_heatmap_svg(const ModelMetrics& model) {
  const std::size_t k = model.labels.size();
  constexpr double label_size = 13;
  double widest = 0, widest_count = 0;
  for (const auto& l : model.labels) widest = std::max(widest, eval::text_width(l, label_size));
  for (const auto& row : model.confusion) {
    for (std::size_t c : row) widest_count = std::max(widest_count, eval::text_width(std::to_string(c), 15));
  }
  // Cells grow to fit the column labels upright, up to a point; longer labels are drawn tilted.
  const bool tilt = widest + 14 > 110;
  const double cell = std::max({68.0, widest_count + 20, tilt ? 0.0 : widest + 14});
  const double col_label_h = tilt ? widest * std::sin(40.0 * M_PI / 180.0) + 14 : 24;

  const double left = 40 + widest + 14;  // "True" title, then the row labels
  const double top = 58 + col_label_h;   // title, "Predicted", then the column labels
  const double grid = cell * static_cast<double>(k);
  const double legend_x = left + grid + 28;
  const double title_w = eval::text_width(model.model + ": confusion matrix", 16);
  const double width = std::max(legend_x + 80, title_w + 40);
  const double height = top + grid + 30;

  Svg svg(width, height, model.model + ": confusion matrix");
  svg.text(width / 2, 24, model.model + ": confusion matrix", 16, "middle", "font-weight=\"bold\" fill=\"#222222\"");
  svg.text(left + grid / 2, 50, "Predicted", 13, "middle", "font-weight=\"bold\" fill=\"#222222\"");
  svg.text(18, top + grid / 2, "True", 13, "middle", "font-weight=\"bold\" fill=\"#222222\"", -90);

  for (std::size_t j = 0; j < k; ++j) {
    const double cx = left + (j + 0.5) * cell;
    if (tilt) {
      svg.text(cx - 4, top - 8, model.labels[j], label_size, "start", "fill=\"#222222\"", -40);
    } else {
      svg.text(cx, top - 8, model.labels[j], label_size, "middle", "fill=\"#222222\"");
    }
  }
  for (std::size_t i = 0; i < k; ++i) {
    const double cy = top + (i + 0.5) * cell;
    svg.text(left - 10, cy + 4.5, model.labels[i], label_size, "end", "fill=\"#222222\"");
    std::size_t row_total = 0;
    for (std::size_t c : model.confusion[i]) row_total += c;
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t count = model.confusion[i][j];
      const double share = row_total > 0 ? static_cast<double>(count) / static_cast<double>(row_total) : 0.0;
      const double x = left + j * cell, y = top + i * cell;
      svg.rect(x, y, cell, cell, eval::blue_ramp(share), "stroke=\"#ffffff\" stroke-width=\"2\"",
               fmt::format("true {}, predicted {}: {}", model.labels[i], model.labels[j], count));
      // Empty cells in grey so the eye goes to where predictions fell.
      const char* ink = share > 0.5 ? "#ffffff" : count == 0 ? "#9a9a9a" : "#222222";
      svg.text(x + cell / 2, y + cell / 2 + 2, std::to_string(count), 15, "middle",
               fmt::format("font-weight=\"bold\" fill=\"{}\"", ink));
      if (row_total > 0) {
        svg.text(x + cell / 2, y + cell / 2 + 17, fmt::format("{:.1f}%", 100 * share), 10, "middle",
                 fmt::format("fill=\"{}\"", ink));
      }
    }
  }
  // Diagonal outlined so the correct predictions stand out even where a row is empty.
  for (std::size_t i = 0; i < k; ++i) {
    svg.rect(left + i * cell + 1, top + i * cell + 1, cell - 2, cell - 2, "none",
             "stroke=\"#D55E00\" stroke-width=\"2\"");
  }

  // Colour key: the share of the true row that a cell holds.
  std::string defs = "<defs><linearGradient id=\"share\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
  for (int s = 0; s <= 8; ++s) {
    defs += fmt::format("<stop offset=\"{:.3f}\" stop-color=\"{}\"/>", s / 8.0, eval::blue_ramp(s / 8.0));
  }
  defs += "</linearGradient></defs>";
  svg.raw(defs);
  const double key_h = std::max(grid, 120.0);
  svg.rect(legend_x, top, 14, key_h, "url(#share)", "stroke=\"#888888\" stroke-width=\"1\"");
  for (int pct = 0; pct <= 100; pct += 50) {
    const double y = top + key_h * (1 - pct / 100.0);
    svg.line(legend_x + 14, y, legend_x + 18, y, "#444444", 1);
    svg.text(legend_x + 21, y + 4, std::to_string(pct) + "%", 11, "start", "fill=\"#444444\"");
  }
  svg.text(legend_x + 64, top + key_h / 2, "share of true row", 11, "middle", "fill=\"#444444\"", -90);
  return svg.str();
}

}  // namespace cbostm
