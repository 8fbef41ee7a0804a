#include <cbostm/match/recorder.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/core/frame_camera.hpp>
#include <cbostm/core/occupancy.hpp>
#include <cbostm/core/visibility.hpp>

#include <fmt/core.h>

namespace cbostm {

Template record_template(const Frame& frame, const Eigen::Isometry3d& W_T_S, const ObjectSpec& object,
                         const std::string& label, const std::string& robot, const std::string& recorded_at) {
  if (!object.has_label(label)) {
    std::string known;
    for (const auto& l : object.labels) known += (known.empty() ? "" : ", ") + l;
    throw Error(fmt::format("label '{}' is not a label of {} (labels: {})", label, object.id, known));
  }
  const AreaOccupancy occ = count_area_occupancy(frame.points, W_T_S, object.area, object.grid);
  Template t;
  t.object_id = object.id;
  t.label = label;
  t.robot = robot;
  t.grid = object.grid;
  t.fingerprint = area_fingerprint(object);
  t.source = frame.source;
  t.recorded_at = recorded_at;
  t.points = occ.points_in_area;
  t.bits = signature_from_counts(occ.counts, object.min_points);
  // What the frame saw of each cell, so frames can later be matched on what both saw.
  if (object.visibility)
    if (const auto K = frame_camera(frame))
      t.sight = cell_sight(look_at_half_cells(frame, *K, W_T_S, object.area, object.grid));
  if (object.shift_search) {
    const HalfCellOccupancy half = count_half_cell_occupancy(frame.points, W_T_S, object.area, object.grid);
    for (const ShiftedSignature& s : shifted_signatures(half, object.min_points))
      if (!s.shift.isZero()) t.shifted.push_back(s.signature);
  }
  return t;
}

std::filesystem::path reference_cloud_file(const std::filesystem::path& template_file) {
  return std::filesystem::path(template_file).replace_extension(".reference.pcd");
}

std::filesystem::path reference_model_file(const std::filesystem::path& template_file) {
  return std::filesystem::path(template_file).replace_extension(".model.pcd");
}

}  // namespace cbostm
