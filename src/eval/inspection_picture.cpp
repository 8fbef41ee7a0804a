#include <cbostm/eval/inspection_picture.hpp>

#include "util/atomic_file.hpp"
#include "viz/canvas.hpp"
#include "viz/colour_bar.hpp"
#include <cbostm/core/error.hpp>
#include <cbostm/core/frame_camera.hpp>
#include <cbostm/core/frame_view.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace cbostm {
namespace {

using viz::Rgb;
using viz::detail::Align;
using viz::detail::Canvas;

constexpr Rgb kInk = {40, 40, 40};
constexpr Rgb kOccupied = {45, 45, 60};
constexpr Rgb kFree = {255, 255, 255};
constexpr Rgb kOccluded = {245, 166, 35};
constexpr Rgb kNoReturn = {150, 190, 230};
constexpr Rgb kOutOfView = {215, 215, 215};
constexpr Rgb kDisagrees = {220, 30, 30};
constexpr double kFont = 12, kLine = 17;

// How one cell of a signature reads: occupied, or free / why unseen where the sight is known.
Rgb cell_colour(const Signature& bits, const CellSight* sight, std::size_t i) {
  if (bits.test(i)) return kOccupied;
  if (!sight || i >= sight->size()) return kFree;
  switch (sight->at(i)) {
    case Sight::visible: return kFree;
    case Sight::occluded: return kOccluded;
    case Sight::no_return: return kNoReturn;
    case Sight::out_of_view: return kOutOfView;
  }
  return kFree;
}

// The slices: along the grid axis with the fewest cells; each slice shows the other two axes, the
// first across and the second upwards.
struct Slicing {
  int along = 1, across = 0, up = 2;
  std::array<int, 3> n{};
  explicit Slicing(const GridShape& g) : n{g.nx, g.ny, g.nz} {
    along = static_cast<int>(std::min_element(n.begin(), n.end()) - n.begin());
    across = along == 0 ? 1 : 0;
    up = along == 2 ? 1 : 2;
  }
  [[nodiscard]] std::size_t index(const GridShape& g, int slice, int a, int u) const {
    std::array<int, 3> c{};
    c[static_cast<std::size_t>(along)] = slice;
    c[static_cast<std::size_t>(across)] = a;
    c[static_cast<std::size_t>(up)] = u;
    return g.index(c[0], c[1], c[2]);
  }
  [[nodiscard]] double width(double cell, double gap) const {
    return n[static_cast<std::size_t>(along)] * (n[static_cast<std::size_t>(across)] * cell + gap) - gap;
  }
  [[nodiscard]] double height(double cell) const { return n[static_cast<std::size_t>(up)] * cell; }
};

struct CellRow {
  std::string caption;
  const Signature* bits;
  const CellSight* sight;
  const Signature* compare_to = nullptr;  // the frame's cells, for a template's row
  const Signature* known = nullptr;       // the cells the match compared (nullptr: all)
};

std::size_t draw_cells(Canvas& canvas, const ObjectSpec& object, const CellRow& row, double x, double y, double cell,
                       double gap) {
  const Slicing s(object.grid);
  std::size_t disagreeing = 0;
  const auto& n = s.n;
  for (int k = 0; k < n[static_cast<std::size_t>(s.along)]; ++k) {
    const double x0 = x + k * (n[static_cast<std::size_t>(s.across)] * cell + gap);
    for (int a = 0; a < n[static_cast<std::size_t>(s.across)]; ++a)
      for (int u = 0; u < n[static_cast<std::size_t>(s.up)]; ++u) {
        const std::size_t i = s.index(object.grid, k, a, u);
        if (i >= row.bits->size()) continue;
        const double cx = x0 + a * cell, cy = y + (n[static_cast<std::size_t>(s.up)] - 1 - u) * cell;
        canvas.fill_rect(cx, cy, cell, cell, cell_colour(*row.bits, row.sight, i));
        canvas.stroke_rect(cx, cy, cell, cell, {200, 200, 200}, 0.5);
        const bool counted = !row.known || (i < row.known->size() && row.known->test(i));
        if (row.compare_to && counted && i < row.compare_to->size() && row.compare_to->test(i) != row.bits->test(i)) {
          canvas.stroke_rect(cx + 1, cy + 1, cell - 2, cell - 2, kDisagrees, 2.0);
          ++disagreeing;
        }
      }
    canvas.stroke_rect(x0, y, n[static_cast<std::size_t>(s.across)] * cell, s.height(cell), kInk, 1.0);
  }
  return disagreeing;
}

// Pixel of a world point in the frame's camera; nullopt behind it.
std::optional<Eigen::Vector2d> pixel_of(const Eigen::Vector3d& p_W, const Eigen::Isometry3d& S_T_W, const PinholeIntrinsics& K) {
  const Eigen::Vector3d p = S_T_W * p_W;
  if (!(p.z() > 0.05)) return std::nullopt;
  return Eigen::Vector2d(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
}

void draw_area_box(Canvas& canvas, const ObjectSpec& object, const Eigen::Isometry3d& W_T_S, const PinholeIntrinsics& K,
                   double x, double y) {
  const Eigen::Isometry3d S_T_W = W_T_S.inverse();
  const Eigen::Isometry3d W_T_A = object.area.W_T_A();
  const Eigen::Vector3d h = object.area.size / 2;
  auto corner = [&](int i) {
    return W_T_A * Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  };
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4}) {
      const int j = i | bit;
      if (j == i) continue;
      const auto a = pixel_of(corner(i), S_T_W, K), b = pixel_of(corner(j), S_T_W, K);
      if (!a || !b) continue;
      canvas.line(x + a->x(), y + a->y(), x + b->x(), y + b->y(), {255, 255, 255}, 3.0);
      canvas.line(x + a->x(), y + a->y(), x + b->x(), y + b->y(), kInk, 1.2);
    }
}

void draw_pose_axes(Canvas& canvas, const Eigen::Isometry3d& W_T_O, const Eigen::Isometry3d& W_T_S, const PinholeIntrinsics& K,
                    double x, double y) {
  const Eigen::Isometry3d S_T_W = W_T_S.inverse();
  const auto o = pixel_of(W_T_O.translation(), S_T_W, K);
  if (!o) return;
  const std::array<Rgb, 3> colours = {Rgb{230, 25, 25}, Rgb{20, 170, 40}, Rgb{30, 60, 230}};
  for (int k = 0; k < 3; ++k) {
    const auto e = pixel_of(W_T_O * (0.3 * Eigen::Vector3d::Unit(k)), S_T_W, K);
    if (e) canvas.line(x + o->x(), y + o->y(), x + e->x(), y + e->y(), colours[static_cast<std::size_t>(k)], 3.0);
  }
}

std::string percent(double v) { return fmt::format("{:.0f} %", 100 * v); }

std::vector<std::string> figures(const InspectionPictureInput& in) {
  const ObjectInspection& o = in.inspection;
  const Classification& c = o.match;
  std::vector<std::string> lines;
  std::string head = fmt::format("{} ({}): {}", c.object_id, c.model, o.label);
  if (!o.state.empty()) head += fmt::format(" [{}]", o.state);
  if (in.truth) head += fmt::format("    truth: {}", *in.truth);
  lines.push_back(head);
  lines.push_back(fmt::format("best {} {:.3f}, runner-up {} {:.3f} (margin {:.3f}), reject below {:.3f}{}", c.best_match, c.score,
                              c.runner_up.empty() ? "-" : c.runner_up, c.runner_up_score, c.score - c.runner_up_score,
                              c.threshold, c.rejected ? ": rejected" : ""));
  std::string where = fmt::format("{} points in the area", c.points);
  if (c.shift != Eigen::Vector3i::Zero()) where += fmt::format(", read at a shift of ({}, {}, {}) half cells", c.shift.x(), c.shift.y(), c.shift.z());
  if (c.visibility) {
    const AreaVisibility& v = *c.visibility;
    where += fmt::format("; of {} cells the templates saw: {} seen, {} hidden, {} out of view", v.expected,
                         percent(v.seen_share), percent(v.hidden_share), percent(v.out_of_view_share));
    if (std::isfinite(v.blocker_depth)) where += fmt::format(", hidden by something {:.2f} m from the sensor", v.blocker_depth);
  }
  lines.push_back(where);
  if (o.pose) {
    const auto t = o.pose->W_T_O.translation();
    lines.push_back(fmt::format("pose xyz [{:.3f}, {:.3f}, {:.3f}] fitness {:.2f} rmse {:.3f} m", t.x(), t.y(), t.z(), o.pose->fitness, o.pose->rmse));
  } else if (o.pose_status != PoseStatus::no_reference) {
    lines.push_back(fmt::format("pose: {}{}", to_string(o.pose_status), o.pose_reason.empty() ? "" : ": " + o.pose_reason));
  }
  return lines;
}

std::string template_caption(const char* role, const Template* t, double score) {
  if (!t) return fmt::format("{}: none", role);
  const std::string source = std::filesystem::path(t->source).filename().string();
  return fmt::format("{}: {} {:.3f}  {}", role, t->label, score, source);
}

}  // namespace

std::string inspection_picture(const InspectionPictureInput& in, viz::PictureFormat format) {
  in.scale.validate();
  const Frame& f = in.frame;
  const Classification& c = in.inspection.match;
  const bool depth_view = f.organised() && f.points.size() == static_cast<std::size_t>(f.width) * f.height;
  const Slicing slicing(in.object.grid);
  // Cells as large as fit, 6 to 16 px.
  constexpr double kGap = 6;
  const double image_w = depth_view ? f.width : 640.0;
  const double slices = slicing.n[static_cast<std::size_t>(slicing.along)];
  const double cell = std::clamp(std::floor((std::max(image_w, 640.0) - 24 - kGap * (slices - 1)) / slicing.width(1, 0)), 6.0, 16.0);
  const double cells_w = slicing.width(cell, kGap);
  const double width = std::max({image_w, cells_w + 24, 640.0});
  const std::vector<std::string> lines = figures(in);
  const double image_h = depth_view ? f.height + viz::detail::kColourBarHeight : 0;
  const double figures_h = (lines.size() + 1) * kLine + 8;
  const double row_h = slicing.height(cell) + kLine + 10;
  const double legend_h = 2 * kLine + 12;
  Canvas canvas(static_cast<int>(width), static_cast<int>(image_h + figures_h + 3 * row_h + legend_h + 8), format);

  double y = 0;
  if (depth_view) {
    viz::detail::RgbPixels img;
    img.width = static_cast<int>(f.width);
    img.height = static_cast<int>(f.height);
    img.pixels.reserve(f.points.size());
    for (const auto& p : f.points) img.pixels.push_back(viz::depth_colour(p.z(), in.scale));
    const double x0 = (width - f.width) / 2;
    canvas.pixels(img, x0, 0);
    if (const auto K = frame_camera(FrameView(f))) {
      draw_area_box(canvas, in.object, in.W_T_S, *K, x0, 0);
      if (in.inspection.pose) draw_pose_axes(canvas, in.inspection.pose->W_T_O, in.W_T_S, *K, x0, 0);
    } else {
      canvas.text(x0 + 8, 18, "no camera model for this frame: the area is not outlined", kFont, {255, 255, 255});
    }
    viz::detail::draw_colour_bar(canvas, f.height, in.scale);
    y = image_h;
  }
  y += kLine;
  if (!in.title.empty()) {
    canvas.text(12, y, in.title, kFont, kInk, Align::left, true);
    y += kLine;
  }
  for (std::size_t i = 0; i < lines.size(); ++i, y += kLine) canvas.text(12, y, lines[i], kFont, kInk, Align::left, i == 0);
  y += 8;

  const CellSight* frame_sight = c.visibility ? &c.visibility->sight : nullptr;
  const Signature* known = c.known.size() == c.signature.size() ? &c.known : nullptr;
  const std::array<CellRow, 3> rows = {
      CellRow{"this frame", &c.signature, frame_sight},
      CellRow{template_caption("closest template", in.closest.best, in.closest.best_score),
              in.closest.best ? &in.closest.best->bits : nullptr,
              in.closest.best && in.closest.best->sight ? &*in.closest.best->sight : nullptr, &c.signature, known},
      CellRow{template_caption("runner-up", in.closest.runner_up, in.closest.runner_up_score),
              in.closest.runner_up ? &in.closest.runner_up->bits : nullptr,
              in.closest.runner_up && in.closest.runner_up->sight ? &*in.closest.runner_up->sight : nullptr, &c.signature, known},
  };
  const char* axes = "xyz";
  for (const CellRow& row : rows) {
    std::string caption = row.caption;
    if (row.bits) {
      const double cy = y + kLine;
      const std::size_t n = draw_cells(canvas, in.object, row, 12, cy, cell, kGap);
      if (row.compare_to) caption += fmt::format("  ({} cells disagree with the frame)", n);
    }
    canvas.text(12, y + kLine - 5, caption, kFont, kInk);
    y += row_h;
  }
  // Legend.
  double x = 12;
  const double ly = y + 4;
  for (const auto& [colour, name] : std::array<std::pair<Rgb, const char*>, 5>{
           {{kOccupied, "occupied"}, {kFree, "free"}, {kOccluded, "hidden"}, {kNoReturn, "no return"}, {kOutOfView, "out of view"}}}) {
    canvas.fill_rect(x, ly, 12, 12, colour);
    canvas.stroke_rect(x, ly, 12, 12, kInk, 0.5);
    canvas.text(x + 16, ly + 10, name, kFont - 1, kInk);
    x += 16 + canvas.text_width(name, kFont - 1) + 14;
  }
  if (!c.visibility) {
    // Without the frame's sight (an unorganised frame, templates without it) an empty cell may be
    // free or unseen: the picture cannot tell, and neither could the match.
    canvas.text(x, ly + 10, "(empty: free or unseen, this frame cannot tell)", kFont - 1, kInk);
    x += canvas.text_width("(empty: free or unseen, this frame cannot tell)", kFont - 1) + 14;
  }
  canvas.stroke_rect(x, ly, 12, 12, kDisagrees, 2.0);
  canvas.text(x + 16, ly + 10, "disagrees with the frame", kFont - 1, kInk);
  canvas.text(12, ly + 10 + kLine,
              fmt::format("slices along the area's {} (left to right), each showing {} across and {} upwards", axes[slicing.along],
                          axes[slicing.across], axes[slicing.up]),
              kFont - 1, kInk);
  return canvas.finish();
}

void write_inspection_picture(const std::filesystem::path& path, const InspectionPictureInput& in) {
  write_file_atomically(path, inspection_picture(in, viz::picture_format(path)));
}

}  // namespace cbostm
