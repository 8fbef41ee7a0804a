#include "results.hpp"

#include "pose_arg.hpp"

#include <cbostm/core/rotation.hpp>

#include <pybind11/stl.h>

#include <cmath>

namespace cbostm::python {

namespace {

using namespace py::literals;

py::object result_class(const char* name) { return py::module_::import("cbostm.results").attr(name); }

py::object none_if_empty(const std::string& s) { return s.empty() ? py::object(py::none()) : py::object(py::str(s)); }
py::object none_if_nan(double x) { return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none()); }
template <typename T>
py::object none_or(const std::optional<T>& v) {
  return v ? py::cast(*v) : py::object(py::none());
}
py::tuple triple(const Eigen::Vector3d& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

py::object visibility_result(const Classification& c) {
  if (!c.visibility) return py::none();
  const AreaVisibility& v = *c.visibility;
  // The cells as `cboscan classify --json` counts them (inspection_json.cpp).
  std::size_t occupied = 0, free = 0, unseen = 0;
  for (std::size_t i = 0; i < v.sight.size(); ++i) switch (cell_state(c.signature, v.sight, i)) {
      case CellState::occupied: ++occupied; break;
      case CellState::free: ++free; break;
      case CellState::unseen: ++unseen; break;
    }
  py::dict cells("occupied"_a = occupied, "free"_a = free, "unseen"_a = unseen);
  return result_class("Visibility")("cells"_a = cells, "expected"_a = v.expected, "seen_share"_a = v.seen_share,
                                    "hidden_share"_a = v.hidden_share, "out_of_view_share"_a = v.out_of_view_share,
                                    "blocker_depth"_a = none_if_nan(v.blocker_depth),
                                    "blocker_gap"_a = none_if_nan(v.blocker_gap), "obstructed"_a = v.obstructed);
}

}  // namespace

py::object pose_result(const PoseEstimate& p) {
  return result_class("Pose")("W_T_O"_a = matrix_of(p.W_T_O), "xyz"_a = triple(p.W_T_O.translation()),
                              "rpy"_a = triple(rpy_deg_from_rotation(p.W_T_O.linear())), "fitness"_a = p.fitness,
                              "rmse"_a = p.rmse, "angle"_a = none_or(p.angle_deg));
}

py::object object_result(const ObjectInspection& o, std::string_view file) {
  const Classification& c = o.match;
  return result_class("ObjectResult")(
      "file"_a = std::string(file), "object"_a = c.object_id, "model"_a = c.model, "label"_a = o.label,
      "state"_a = o.state, "score"_a = c.score, "runner_up"_a = none_if_empty(c.runner_up),
      "runner_up_score"_a = c.runner_up_score, "points"_a = c.points, "best_match"_a = c.best_match,
      "rejected"_a = c.rejected, "threshold"_a = c.threshold, "label_from"_a = o.label_from_angle ? "angle" : "templates",
      "pose"_a = o.pose ? pose_result(*o.pose) : py::object(py::none()), "visibility"_a = visibility_result(c),
      "pose_status"_a = to_string(o.pose_status), "pose_reason"_a = o.pose_reason,
      "shift"_a = py::make_tuple(c.shift.x(), c.shift.y(), c.shift.z()),
      "reference_W_T_O"_a = o.reference_W_T_O ? py::object(matrix_of(*o.reference_W_T_O)) : py::object(py::none()),
      "json"_a = inspection_json(o, file));
}

py::list object_results(const std::vector<ObjectInspection>& objects, std::string_view file) {
  return list_of(objects, [&](const ObjectInspection& o) { return object_result(o, file); });
}

py::object template_result(const Template& t) {
  return result_class("TemplateInfo")("object"_a = t.object_id, "label"_a = t.label, "robot"_a = none_if_empty(t.robot),
                                      "source"_a = t.source, "recorded_at"_a = t.recorded_at, "points"_a = t.points,
                                      "occupied"_a = t.bits.count(), "cells"_a = t.bits.size(),
                                      "file"_a = none_if_empty(t.file.string()),
                                      "reference"_a = none_if_empty(t.reference.string()));
}

py::object site_object_result(const ObjectSpec& o) {
  py::dict states;
  for (const std::string& label : o.labels) states[py::str(label)] = o.state_of(label);
  return result_class("SiteObject")("id"_a = o.id, "model"_a = o.model, "labels"_a = o.labels, "states"_a = states,
                                    "W_T_A"_a = matrix_of(o.area.W_T_A()), "size"_a = triple(o.area.size),
                                    "grid"_a = py::make_tuple(o.grid.nx, o.grid.ny, o.grid.nz),
                                    "hinged"_a = o.hinge.has_value());
}

py::object robot_result(const RobotSpec& r) {
  py::object K = py::none();
  if (r.intrinsics)
    K = py::dict("width"_a = r.intrinsics->width, "height"_a = r.intrinsics->height, "fx"_a = r.intrinsics->fx,
                 "fy"_a = r.intrinsics->fy, "cx"_a = r.intrinsics->cx, "cy"_a = r.intrinsics->cy);
  return result_class("Robot")("name"_a = r.name, "R_T_S"_a = matrix_of(r.R_T_S), "intrinsics"_a = K,
                               "depth_scale"_a = none_or(r.depth_scale));
}

py::object observation_result(const MapObservation& o) {
  return result_class("Observation")(
      "id"_a = o.id, "frame"_a = o.frame, "stamp"_a = o.stamp, "robot"_a = none_if_empty(o.robot),
      "object"_a = o.object_id, "model"_a = o.model, "label"_a = o.label, "state"_a = o.state, "score"_a = o.score,
      "runner_up"_a = none_if_empty(o.runner_up), "runner_up_score"_a = o.runner_up_score, "rejected"_a = o.rejected,
      "points"_a = o.points, "truth"_a = none_if_empty(o.truth),
      "pose"_a = o.pose ? pose_result(*o.pose) : py::object(py::none()), "seen_share"_a = none_or(o.seen_share),
      "hidden_share"_a = none_or(o.hidden_share), "blocker_depth"_a = none_or(o.blocker_depth));
}

py::object alert_result(const MapAlert& a) {
  return result_class("Alert")("id"_a = a.id, "object"_a = a.object_id, "kind"_a = a.kind, "raised"_a = a.raised,
                               "raised_robot"_a = none_if_empty(a.raised_robot), "detail"_a = a.detail,
                               "cleared"_a = none_or(a.cleared), "cleared_robot"_a = none_if_empty(a.cleared_robot),
                               "cleared_detail"_a = none_if_empty(a.cleared_detail), "raised_by"_a = a.raised_by,
                               "cleared_by"_a = a.cleared_by);
}

py::object map_object_result(const MapObject& o) {
  const py::list alerts = list_of(o.open_alerts, alert_result);
  return result_class("MapObject")("id"_a = o.id, "model"_a = o.model, "area"_a = o.area,
                                   "expected_state"_a = none_if_empty(o.expected_state),
                                   "last"_a = o.last ? observation_result(*o.last) : py::object(py::none()),
                                   "open_alerts"_a = alerts);
}

}  // namespace cbostm::python
