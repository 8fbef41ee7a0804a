#include <cbostm/inspector.hpp>

#include <cbostm/core/rotation.hpp>

#include "util/json.hpp"

#include <cmath>

namespace cbostm {

namespace {

// null where the frame or the templates cannot tell what was seen (docs/method.md#visibility).
void write_visibility(JsonWriter& w, const Classification& c) {
  w.key("visibility");
  if (!c.visibility) {
    w.null();
    return;
  }
  const AreaVisibility& v = *c.visibility;
  const auto number_or_null = [&](const char* key, double x) {
    w.key(key);
    if (std::isfinite(x)) w.value(x);
    else w.null();
  };
  w.begin_object();
  std::size_t occupied = 0, free = 0, unseen = 0;
  for (std::size_t i = 0; i < v.sight.size(); ++i) switch (cell_state(c.signature, v.sight, i)) {
      case CellState::occupied: ++occupied; break;
      case CellState::free: ++free; break;
      case CellState::unseen: ++unseen; break;
    }
  w.key("cells").begin_object();
  w.key("occupied").value(occupied).key("free").value(free).key("unseen").value(unseen);
  w.end_object();
  w.key("expected").value(v.expected);
  w.key("seen_share").value(v.seen_share);
  w.key("hidden_share").value(v.hidden_share);
  w.key("out_of_view_share").value(v.out_of_view_share);
  number_or_null("blocker_depth", v.blocker_depth);
  number_or_null("blocker_gap", v.blocker_gap);
  w.key("obstructed").value(v.obstructed);
  w.end_object();
}

void write_inspection(JsonWriter& w, const ObjectInspection& o, std::string_view file) {
  const Classification& c = o.match;
  w.begin_object();
  w.key("file").value(file);
  w.key("object").value(c.object_id);
  w.key("model").value(c.model);
  w.key("label").value(o.label);
  w.key("score").value(c.score);
  if (c.runner_up.empty()) w.key("runner_up").null();
  else w.key("runner_up").value(c.runner_up);
  w.key("runner_up_score").value(c.runner_up_score);
  w.key("points").value(c.points);
  w.key("best_match").value(c.best_match);
  w.key("rejected").value(c.rejected);
  w.key("threshold").value(c.threshold);
  if (o.pose) {
    const Eigen::Vector3d xyz = o.pose->W_T_O.translation();
    const Eigen::Vector3d rpy = rpy_deg_from_rotation(o.pose->W_T_O.linear());
    w.key("pose").begin_object();
    w.key("xyz").begin_array().value(xyz.x()).value(xyz.y()).value(xyz.z()).end_array();
    w.key("rpy").begin_array().value(rpy.x()).value(rpy.y()).value(rpy.z()).end_array();
    w.key("fitness").value(o.pose->fitness);
    w.end_object();
    if (o.pose->angle_deg) w.key("angle").value(*o.pose->angle_deg);
  }
  w.key("label_from").value(o.label_from_angle ? "angle" : "templates");
  write_visibility(w, c);
  w.end_object();
}

}  // namespace

std::string inspection_json(const ObjectInspection& o, std::string_view file) {
  JsonWriter w;
  write_inspection(w, o, file);
  return w.str();
}

std::string frame_answer_json(const FrameAnswer& a) {
  JsonWriter w;
  w.begin_object();
  w.key("source").value(a.source);
  if (a.stamp) w.key("stamp").value_fixed(*a.stamp, 9);
  else w.key("stamp").null();
  w.key("status").value(a.status);
  if (!a.reason.empty()) w.key("reason").value(a.reason);
  if (a.latency_ms) w.key("latency_ms").value(*a.latency_ms);
  w.key("objects").begin_array();
  for (const ObjectInspection& o : a.objects) write_inspection(w, o, a.source);
  w.end_array();
  w.end_object();
  return w.str();
}

}  // namespace cbostm
