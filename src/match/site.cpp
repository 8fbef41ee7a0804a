#include <cbostm/match/site.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>

#include "match/intrinsics_yaml.hpp"
#include "match/yaml_util.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>

namespace cbostm {
namespace {

// Ids and labels become directory and file names, so keep them to a portable alphabet.
bool is_safe_name(const std::string& s) {
  return !s.empty() && s.size() <= 64 && s != "." && s != ".." &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
         });
}

void check_name(const yaml::Reader& r, const YAML::Node& at, std::string_view key, const std::string& name) {
  if (!is_safe_name(name))
    r.fail(at, key,
           fmt::format("'{}' is not a valid name (use 1-64 letters, digits, '_', '-', '.')", yaml::excerpt(name)));
}

// The sensor's intrinsics: a map {width, height, fx, fy, cx, cy}, or the name of an intrinsics
// file (relative to the site file).
PinholeIntrinsics parse_intrinsics(const yaml::Reader& r, const YAML::Node& node) {
  if (node.IsScalar()) {
    std::filesystem::path file = node.Scalar();
    if (file.is_relative()) file = r.file().parent_path() / file;
    const DepthCamera camera = read_camera_intrinsics(file);
    return camera.K;
  }
  r.expect_map(node, "intrinsics", {"width", "height", "fx", "fy", "cx", "cy"});
  return yaml::pinhole_from_map(r, node);
}

RobotSpec parse_robot(const yaml::Reader& r, const std::string& name, const YAML::Node& node) {
  r.expect_map(node, "robot " + name, {"sensor"});
  const YAML::Node sensor = r.required(node, "sensor");
  r.expect_map(sensor, "sensor", {"xyz", "rpy", "intrinsics", "depth_scale"});
  RobotSpec robot;
  robot.name = name;
  robot.R_T_S = pose_from_xyz_rpy_deg(r.vec3(sensor, "xyz"), r.vec3(sensor, "rpy"));
  if (const YAML::Node k = sensor["intrinsics"]; k.IsDefined() && !k.IsNull()) robot.intrinsics = parse_intrinsics(r, k);
  if (const YAML::Node s = sensor["depth_scale"]; s.IsDefined() && !s.IsNull()) {
    const double scale = r.as_number(s, "depth_scale");
    if (!(scale > 0)) r.fail(s, "depth_scale", "must be > 0 (metres per unit of the depth image)");
    robot.depth_scale = scale;
  }
  return robot;
}

AreaBox parse_area(const yaml::Reader& r, const YAML::Node& node) {
  r.expect_map(node, "area", {"center", "size", "rpy"});
  AreaBox area;
  area.center = r.vec3(node, "center");
  area.size = r.vec3(node, "size");
  if ((area.size.array() <= 0.0).any() || (area.size.array() > 100.0).any())
    r.fail(node["size"], "area.size", "each edge must be > 0 and <= 100 m");
  if (node["rpy"].IsDefined()) area.rpy_deg = r.vec3(node, "rpy");
  return area;
}

GridShape parse_grid(const yaml::Reader& r, const YAML::Node& node) {
  if (!node.IsSequence() || node.size() != 3) r.fail(node, "grid", "expected [nx, ny, nz], e.g. [7, 5, 10]");
  long n[3];
  for (std::size_t i = 0; i < 3; ++i) {
    n[i] = r.as_integer(node[i], "grid");
    if (n[i] < 1 || n[i] > 1024) r.fail(node[i], "grid", "each count must be in 1..1024");
  }
  if (n[0] * n[1] * n[2] > kMaxGridCells)
    r.fail(node, "grid", fmt::format("{} cells; at most {} (kMaxGridCells, docs/site-file.md)", n[0] * n[1] * n[2],
                                     kMaxGridCells));
  return {static_cast<int>(n[0]), static_cast<int>(n[1]), static_cast<int>(n[2])};
}

// One reject threshold: a number in [0, 1] or auto.
std::pair<RejectRule::Kind, double> parse_threshold(const yaml::Reader& r, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar() && node.Scalar() == "auto") return {RejectRule::Kind::automatic, 0.0};
  if (!node.IsScalar()) r.fail(node, key, "expected a number in [0, 1] or auto");
  const double v = r.as_number(node, key);
  if (v < 0.0 || v > 1.0) r.fail(node, key, fmt::format("{} is outside [0, 1]", v));
  return {RejectRule::Kind::fixed, v};
}

TimeWindow parse_window(const yaml::Reader& r, const YAML::Node& node) {
  const std::string text = r.as_string(node, "during");
  int h1 = 0, m1 = 0, h2 = 0, m2 = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d:%d-%d:%d%c", &h1, &m1, &h2, &m2, &tail) != 4 || h1 < 0 || h1 > 24 || h2 < 0 ||
      h2 > 24 || m1 < 0 || m1 > 59 || m2 < 0 || m2 > 59 || (h1 == 24 && m1) || (h2 == 24 && m2))
    r.fail(node, "during", fmt::format("'{}' is not a time window like \"20:00-07:00\"", yaml::excerpt(text)));
  return {h1 * 60 + m1, h2 * 60 + m2};
}

Expectation parse_expect(const yaml::Reader& r, const YAML::Node& node, const ObjectSpec& o) {
  r.expect_map(node, "expect", {"state", "during", "position_tolerance", "rotation_tolerance", "confirm"});
  Expectation e;
  if (const YAML::Node st = node["state"]; st.IsDefined()) {
    if (st.IsSequence()) e.states = r.strings(node, "state");
    else e.states.push_back(r.as_string(st, "state"));
    std::set<std::string> known;
    for (const auto& l : o.labels) known.insert(o.state_of(l));
    known.insert(o.on_reject);
    for (const auto& s : e.states)
      if (!known.count(s)) r.fail(st, "expect.state", fmt::format("'{}' is not a state of {}", yaml::excerpt(s), o.id));
  }
  if (const YAML::Node d = node["during"]; d.IsDefined()) {
    if (d.IsSequence()) {
      for (const auto& w : d) e.during.push_back(parse_window(r, w));
    } else {
      e.during.push_back(parse_window(r, d));
    }
  }
  if (node["position_tolerance"].IsDefined()) {
    e.position_tolerance = r.number(node, "position_tolerance");
    if (*e.position_tolerance <= 0.0) r.fail(node["position_tolerance"], "position_tolerance", "must be > 0 (metres)");
  }
  if (node["rotation_tolerance"].IsDefined()) {
    e.rotation_tolerance = r.number(node, "rotation_tolerance");
    if (*e.rotation_tolerance <= 0.0 || *e.rotation_tolerance > 180.0)
      r.fail(node["rotation_tolerance"], "rotation_tolerance", "must be in (0, 180] degrees");
  }
  if (node["confirm"].IsDefined()) {
    const long c = r.integer(node, "confirm");
    if (c < 1 || c > 1000) r.fail(node["confirm"], "confirm", "must be in 1..1000");
    e.confirm = static_cast<int>(c);
  }
  return e;
}

PoseSpec parse_pose(const yaml::Reader& r, const YAML::Node& node) {
  r.expect_map(node, "pose", {"search", "viewpoint", "min_fitness"});
  PoseSpec p;
  if (node["search"].IsDefined()) {
    const std::string s = r.string(node, "search");
    if (s == "full") p.search = PoseSpec::Search::full;
    else if (s == "yaw") p.search = PoseSpec::Search::yaw;
    else if (s == "nearby") p.search = PoseSpec::Search::nearby;
    else r.fail(node["search"], "pose.search", fmt::format("'{}' is not full, yaw or nearby", yaml::excerpt(s)));
  }
  if (node["viewpoint"].IsDefined()) p.viewpoint = r.boolean(node, "viewpoint");
  if (node["min_fitness"].IsDefined()) {
    p.min_fitness = r.number(node, "min_fitness");
    if (*p.min_fitness < 0.0 || *p.min_fitness > 1.0)
      r.fail(node["min_fitness"], "pose.min_fitness", fmt::format("{} is outside [0, 1]", *p.min_fitness));
  }
  return p;
}

ObjectSpec parse_object(const yaml::Reader& r, const YAML::Node& node) {
  r.expect_map(node, "object", {"id", "model", "area", "grid", "labels", "min_points", "min_area_points",
                                "reject_below", "on_reject", "score", "shift_search", "visibility",
                                "obstructed_above", "states", "expect", "hinge", "pose"});
  ObjectSpec o;
  o.line = r.line(node);
  o.id = r.string(node, "id");
  check_name(r, node["id"], "id", o.id);
  o.model = r.string(node, "model");
  check_name(r, node["model"], "model", o.model);
  o.area = parse_area(r, r.required(node, "area"));
  o.grid = parse_grid(r, r.required(node, "grid"));
  o.labels = r.strings(node, "labels");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < o.labels.size(); ++i) {
    check_name(r, node["labels"][i], "labels", o.labels[i]);
    if (o.labels[i] == "unknown") r.fail(node["labels"][i], "labels", "'unknown' is reserved for rejected frames");
    if (!seen.insert(o.labels[i]).second)
      r.fail(node["labels"][i], "labels", fmt::format("label '{}' appears twice", o.labels[i]));
  }
  if (node["min_points"].IsDefined()) {
    const long v = r.integer(node, "min_points");
    if (v < 1 || v > 1000000) r.fail(node["min_points"], "min_points", "must be in 1..1000000");
    o.min_points = static_cast<std::uint32_t>(v);
  }
  if (node["min_area_points"].IsDefined()) {
    const long v = r.integer(node, "min_area_points");
    if (v < 0 || v > 10000000) r.fail(node["min_area_points"], "min_area_points", "must be in 0..10000000");
    o.min_area_points = static_cast<std::uint32_t>(v);
  }
  if (const YAML::Node rb = node["reject_below"]; rb.IsDefined()) {
    if (rb.IsMap()) {
      if (rb.size() == 0) r.fail(rb, "reject_below", "expected a map of labels -> number in [0, 1] or auto");
      for (const auto& kv : rb) {
        const std::string label = kv.first.Scalar();
        if (label == kOtherLabels) {
          if (o.has_label(label))
            r.fail(kv.first, "reject_below",
                   fmt::format("'{}' is both a label and the key for the labels not listed: rename the label",
                               kOtherLabels));
          const auto [kind, v] = parse_threshold(r, kv.second, "reject_below." + label);
          o.reject_below.kind = kind;
          o.reject_below.threshold = v;
          continue;
        }
        if (!o.has_label(label))
          r.fail(kv.first, "reject_below", fmt::format("'{}' is not one of the labels", yaml::excerpt(label)));
        const auto [kind, v] = parse_threshold(r, kv.second, "reject_below." + label);
        o.reject_below.per_label.push_back({label, kind, v});
      }
      if (o.reject_below.per_label.empty())
        r.fail(rb, "reject_below", fmt::format("'{}' alone: write reject_below: auto (or a number) instead", kOtherLabels));
    } else {
      const auto [kind, v] = parse_threshold(r, rb, "reject_below");
      o.reject_below.kind = kind;
      o.reject_below.threshold = v;
    }
  }
  if (node["on_reject"].IsDefined()) {
    o.on_reject = r.string(node, "on_reject");
    if (o.on_reject != "unknown" && !o.has_label(o.on_reject))
      r.fail(node["on_reject"], "on_reject",
             fmt::format("'{}' is not one of the labels, nor unknown", yaml::excerpt(o.on_reject)));
  }
  for (const auto& p : o.reject_below.per_label)
    if (p.label == o.on_reject)
      r.fail(node["reject_below"], "reject_below",
             fmt::format("'{}' is the on_reject label, which has no templates to be judged against", p.label));
  if (node["score"].IsDefined()) {
    const std::string s = r.string(node, "score");
    if (s == "agreement") o.scoring = Scoring::agreement;
    else if (s == "jaccard") o.scoring = Scoring::jaccard;
    else if (s == "discriminative") o.scoring = Scoring::discriminative;
    else if (s == "auto") o.scoring = Scoring::automatic;
    else
      r.fail(node["score"], "score",
             fmt::format("'{}' is not auto, agreement, jaccard or discriminative", yaml::excerpt(s)));
  }
  // No limit of its own: kMaxGridCells already keeps its half-cell counts under 17 M.
  if (node["shift_search"].IsDefined()) o.shift_search = r.boolean(node, "shift_search");
  if (node["visibility"].IsDefined()) o.visibility = r.boolean(node, "visibility");
  if (node["obstructed_above"].IsDefined()) {
    const double v = r.number(node, "obstructed_above");
    if (!(v >= 0.0 && v <= 1.0)) r.fail(node["obstructed_above"], "obstructed_above", fmt::format("{} is outside [0, 1]", v));
    o.obstructed_above = v;
  }
  if (const YAML::Node st = node["states"]; st.IsDefined()) {
    if (!st.IsMap()) r.fail(st, "states", "expected a map label -> state, e.g. { open_45: open }");
    for (const auto& kv : st) {
      const std::string label = kv.first.Scalar();
      if (!o.has_label(label))
        r.fail(kv.first, "states", fmt::format("'{}' is not one of the labels", yaml::excerpt(label)));
      const std::string state = r.as_string(kv.second, "states");
      check_name(r, kv.second, "states", state);
      o.states[label] = state;
    }
  }
  if (const YAML::Node ex = node["expect"]; ex.IsDefined()) o.expect = parse_expect(r, ex, o);
  if (const YAML::Node h = node["hinge"]; h.IsDefined()) {
    r.expect_map(h, "hinge", {"point", "axis", "angles"});
    Hinge hinge;
    hinge.point = r.vec3(h, "point");
    hinge.axis = r.vec3(h, "axis");
    if (hinge.axis.norm() < 1e-9) r.fail(h["axis"], "hinge.axis", "must not be zero");
    hinge.axis.normalize();
    if (const YAML::Node a = h["angles"]; a.IsDefined()) {
      if (!a.IsMap() || a.size() < 2)
        r.fail(a, "hinge.angles", "expected a map of two or more labels -> opening in degrees, e.g. { closed: 0, open: 90 }");
      for (const auto& kv : a) {
        const std::string label = kv.first.Scalar();
        if (!o.has_label(label))
          r.fail(kv.first, "hinge.angles", fmt::format("'{}' is not one of the labels", yaml::excerpt(label)));
        const double deg = r.as_number(kv.second, "hinge.angles");
        if (!(std::abs(deg) <= 360.0)) r.fail(kv.second, "hinge.angles", fmt::format("{} is not an angle in degrees", deg));
        hinge.angles.emplace_back(label, deg);
      }
    }
    o.hinge = hinge;
  }
  if (const YAML::Node p = node["pose"]; p.IsDefined()) o.pose = parse_pose(r, p);
  return o;
}

template <typename Named>
std::string known_names(const std::vector<Named>& items, std::string Named::*name) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i.*name;
  return out.empty() ? "none" : out;
}

}  // namespace

const char* to_string(Scoring s) {
  switch (s) {
    case Scoring::jaccard: return "jaccard";
    case Scoring::discriminative: return "discriminative";
    case Scoring::automatic: return "auto";
    default: return "agreement";
  }
}

bool ObjectSpec::has_label(const std::string& label) const {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

std::string ObjectSpec::state_of(const std::string& label) const {
  const auto it = states.find(label);
  return it == states.end() ? label : it->second;
}

Eigen::Isometry3d Site::sensor_pose(const std::string& name, const Eigen::Isometry3d& W_T_R) const {
  return W_T_R * robot(name).R_T_S;
}

const ObjectSpec* Site::find_object(const std::string& id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

const ObjectSpec& Site::object(const std::string& id) const {
  if (const ObjectSpec* o = find_object(id)) return *o;
  throw Error(fmt::format("{}: no object '{}' (known: {})", path.string(), id, known_names(objects, &ObjectSpec::id)));
}

const RobotSpec& Site::robot(const std::string& name) const {
  for (const auto& r : robots)
    if (r.name == name) return r;
  throw Error(fmt::format("{}: no robot '{}' (known: {})", path.string(), name, known_names(robots, &RobotSpec::name)));
}

Site load_site(const std::filesystem::path& path) {
  const YAML::Node root = yaml::load_file(path);
  const yaml::Reader r(path);
  if (!root.IsDefined() || root.IsNull()) throw Error(fmt::format("{}: the file is empty", path.string()));
  r.expect_map(root, "site file", {"world_frame", "robots", "objects"});
  Site site;
  site.path = path;
  if (const YAML::Node world = root["world_frame"]; world.IsDefined() && !world.IsNull()) {
    site.world_frame = r.as_string(world, "world_frame");
    // TF frame ids: names as ROS writes them (a leading or inner '/' included), nothing to print oddly.
    const bool printable = std::all_of(site.world_frame.begin(), site.world_frame.end(),
                                       [](char c) { return c > ' ' && c < 127; });
    if (site.world_frame.empty() || site.world_frame.size() > 256 || !printable)
      r.fail(world, "world_frame", fmt::format("'{}' is not a TF frame id (1-256 printable characters, no spaces)",
                                               yaml::excerpt(site.world_frame)));
  }
  if (const YAML::Node robots = root["robots"]; robots.IsDefined() && !robots.IsNull()) {
    if (!robots.IsMap()) r.fail(robots, "robots", "expected a map: name -> { sensor: { xyz, rpy } }");
    for (const auto& kv : robots) {
      const std::string name = kv.first.Scalar();
      check_name(r, kv.first, "robots", name);
      site.robots.push_back(parse_robot(r, name, kv.second));
    }
  }
  const YAML::Node objects = r.required(root, "objects");
  if (!objects.IsSequence() || objects.size() == 0) r.fail(objects, "objects", "expected a non-empty list of objects");
  for (const auto& node : objects) {
    ObjectSpec o = parse_object(r, node);
    if (site.find_object(o.id)) r.fail(node["id"], "id", fmt::format("object '{}' is defined twice", o.id));
    site.objects.push_back(std::move(o));
  }
  return site;
}

std::string area_fingerprint(const ObjectSpec& o) {
  // Quantised to 0.1 mm / 0.01 deg, so that re-typing a site file with the same numbers keeps it.
  const auto q = [](double v, double unit) { return static_cast<long long>(std::llround(v / unit)); };
  const Eigen::Vector3d& c = o.area.center;
  const Eigen::Vector3d& s = o.area.size;
  const Eigen::Vector3d& a = o.area.rpy_deg;
  const std::string canon = fmt::format("grid={}x{}x{};min_points={};center={},{},{};size={},{},{};rpy={},{},{}",
                                        o.grid.nx, o.grid.ny, o.grid.nz, o.min_points, q(c.x(), 1e-4),
                                        q(c.y(), 1e-4), q(c.z(), 1e-4), q(s.x(), 1e-4), q(s.y(), 1e-4),
                                        q(s.z(), 1e-4), q(a.x(), 1e-2), q(a.y(), 1e-2), q(a.z(), 1e-2));
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a: stable across builds and platforms
  for (unsigned char ch : canon) {
    h ^= ch;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace cbostm
