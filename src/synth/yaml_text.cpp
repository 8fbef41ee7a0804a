// The YAML the simulator writes: site.yaml and the truth sidecars. Written as text, in the exact
// schema the site loader and the evaluation read.
#include <cbostm/synth/reference_models.hpp>
#include <cbostm/synth/world.hpp>

#include <cbostm/core/rotation.hpp>

#include <fmt/core.h>

#include <cmath>

namespace cbostm::synth {
namespace {

// Short numbers without "-0".
std::string num(double x, int decimals = 4) {
  std::string s = fmt::format("{:.{}f}", x, decimals);
  while (s.find('.') != std::string::npos && (s.back() == '0' || s.back() == '.')) {
    const bool dot = s.back() == '.';
    s.pop_back();
    if (dot) break;
  }
  if (s == "-0") s = "0";
  return s;
}

std::string vec(const Eigen::Vector3d& v, int decimals = 4) {
  return fmt::format("[{}, {}, {}]", num(v.x(), decimals), num(v.y(), decimals), num(v.z(), decimals));
}

std::string pose(const Eigen::Isometry3d& T) {
  return fmt::format("{{ xyz: {}, rpy: {} }}", vec(T.translation()), vec(rpy_deg_from_rotation(T.linear()), 3));
}

std::string list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

}  // namespace

std::string site_yaml(const World& world) {
  std::string y =
      "# Written by `cboscan synth`: a simulated hall patrolled by robots with Orbbec Astra cameras.\n"
      "# Sensor poses are the NOMINAL mounts (xyz m, rpy deg, R = Rz*Ry*Rx); each robot's real mount\n"
      "# differs by a small fixed bias, as on real robots.\n"
      "robots:\n";
  for (const auto& r : world.robots) y += fmt::format("  {}: {{ sensor: {} }}\n", r.name, pose(r.R_T_S_nominal));
  y += "objects:\n";
  for (const auto& o : world.objects) {
    y += fmt::format("  - id: {}\n    model: {}\n", o.id, to_string(o.model));
    y += fmt::format("    area: {{ center: {}, size: {}, rpy: {} }}\n", vec(o.area.center), vec(o.area.size),
                     vec(o.area.rpy_deg, 3));
    y += fmt::format("    grid: [{}, {}, {}]\n", o.grid.nx, o.grid.ny, o.grid.nz);
    y += fmt::format("    labels: {}\n", list(o.labels));
    // The empty bracket is one tight shape, held to its own threshold; the extinguisher spreads over
    // the robots' localisation, so it takes the threshold of all the templates.
    if (o.model == Model::extinguisher)
      y += "    reject_below: { missing: auto, others: auto }\n    on_reject: obstructed\n";
    // A closed window is one tight shape; an open one any of many (either sash, any angle), too many
    // to record: a frame unlike the closed templates is open.
    if (o.model == Model::window) y += "    reject_below: { closed: auto }\n    on_reject: open\n";
    if (const std::optional<Hinge> h = object_hinge(o)) {  // the leaf frame O turns about it; opening is positive
      auto n = [](double v) { return std::abs(v) < 5e-7 ? 0.0 : v; };  // no "-0"
      // A door's labels name the nearest of 0, 22.5, ..., 90 deg: a measured opening picks the label.
      std::string angles;
      if (o.model == Model::door)
        for (std::size_t i = 0; i < o.labels.size(); ++i)
          angles += fmt::format("{}{}: {:g}", i ? ", " : ", angles: { ", o.labels[i], 22.5 * static_cast<double>(i));
      if (!angles.empty()) angles += " }";
      y += fmt::format("    hinge: {{ point: [{:.6g}, {:.6g}, {:.6g}], axis: [{:.6g}, {:.6g}, {:.6g}]{} }}\n", n(h->point.x()),
                       n(h->point.y()), n(h->point.z()), n(h->axis.x()), n(h->axis.y()), n(h->axis.z()), angles);
    }
    // An upright chair turns about z; its legs and backrest are thinner than the noise spreads their points.
    if (o.model == Model::chair) y += "    pose: { search: yaw, viewpoint: false }\n";
  }
  return y;
}

std::string truth_yaml(const FrameTruth& t) {
  const ObjectState& s = t.state;
  std::string y = fmt::format("object: {}\nmodel: {}\nlabel: {}\nrobot: {}\nstamp: {:.3f}\n", t.object, t.model, s.label,
                              t.robot, t.stamp);
  y += fmt::format("base_pose: {}\nsensor_pose: {}\n", pose(t.base_pose), pose(t.sensor_pose));
  if (t.model == "door") y += fmt::format("angle: {}\n", num(s.angle_deg, 3));
  if (t.model == "window")
    y += fmt::format("sashes: {{ left: {{ open: {}, angle: {} }}, right: {{ open: {}, angle: {} }} }}\n",
                     s.left.open ? "true" : "false", num(s.left.open ? s.left.angle_deg : 0.0, 3),
                     s.right.open ? "true" : "false", num(s.right.open ? s.right.angle_deg : 0.0, 3));
  if (s.W_T_O) y += fmt::format("pose: {}\n", pose(*s.W_T_O));
  if (!s.occluder.empty()) y += fmt::format("occluder: {}\n", s.occluder);
  // Only for line-of-sight occluders, so that in-area datasets keep their bytes.
  if (!std::isnan(s.occluder_distance)) y += fmt::format("occluder_distance: {}\n", num(s.occluder_distance, 3));
  if (!std::isnan(s.hidden_share)) y += fmt::format("hidden_share: {}\n", num(s.hidden_share, 3));
  return y;
}

}  // namespace cbostm::synth
