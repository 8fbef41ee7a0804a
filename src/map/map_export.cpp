#include <cbostm/map/map_export.hpp>

#include "map/map_doc.hpp"

#include "util/atomic_file.hpp"
#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>

#include <fmt/core.h>

#include <cmath>
#include <ctime>
#include <sstream>

namespace cbostm {

using map_detail::Doc;

namespace {

Doc ids(const std::vector<std::int64_t>& v) {
  Doc d = Doc::list();
  for (const auto i : v) d.add(i);
  return d;
}

Doc vec(const Eigen::Vector3d& v) { return Doc::list().add(v.x()).add(v.y()).add(v.z()); }

Doc pose_doc(const PoseEstimate& p) {
  Doc d = Doc::map();
  d.set("xyz", vec(p.W_T_O.translation())).set("rpy", vec(rpy_deg_from_rotation(p.W_T_O.linear())));
  d.set("fitness", p.fitness).set("rmse", p.rmse);
  d.set("angle_deg", p.angle_deg ? Doc(*p.angle_deg) : Doc());
  return d;
}

Doc observation_doc(const MapObservation& o) {
  Doc d = Doc::map();
  d.set("id", o.id).set("stamp", o.stamp).set("time", iso8601_utc(o.stamp)).set("robot", o.robot);
  d.set("object", o.object_id).set("model", o.model).set("label", o.label).set("state", o.state);
  d.set("score", o.score).set("runner_up", o.runner_up.empty() ? Doc() : Doc(o.runner_up));
  d.set("runner_up_score", o.runner_up_score).set("rejected", o.rejected).set("points", o.points);
  d.set("pose", o.pose ? pose_doc(*o.pose) : Doc());
  const auto optional = [](const std::optional<double>& v) { return v ? Doc(*v) : Doc(); };
  d.set("seen_share", optional(o.seen_share)).set("hidden_share", optional(o.hidden_share));
  d.set("blocker_depth", optional(o.blocker_depth));
  if (!o.truth.empty()) d.set("truth", o.truth);
  d.set("frame", o.frame);
  return d;
}

Doc alert_doc(const MapAlert& a) {
  Doc d = Doc::map();
  d.set("id", a.id).set("object", a.object_id).set("kind", a.kind);
  d.set("raised", a.raised).set("raised_time", iso8601_utc(a.raised)).set("raised_robot", a.raised_robot);
  d.set("detail", a.detail).set("raised_by", ids(a.raised_by));
  d.set("open", !a.cleared.has_value());
  d.set("cleared", a.cleared ? Doc(*a.cleared) : Doc());
  d.set("cleared_time", a.cleared ? Doc(iso8601_utc(*a.cleared)) : Doc());
  d.set("cleared_robot", a.cleared ? Doc(a.cleared_robot) : Doc());
  d.set("cleared_detail", a.cleared ? Doc(a.cleared_detail) : Doc());
  d.set("cleared_by", ids(a.cleared_by));
  return d;
}

Doc object_doc(const MapObject& o) {
  Doc d = Doc::map();
  d.set("id", o.id).set("model", o.model).set("area", o.area);
  d.set("expected_state", o.expected_state.empty() ? Doc() : Doc(o.expected_state));
  if (o.last) {
    const MapObservation& l = *o.last;
    d.set("state", l.state).set("label", l.label).set("score", l.score);
    d.set("last_seen", l.stamp).set("last_seen_time", iso8601_utc(l.stamp)).set("last_seen_by", l.robot);
    d.set("pose", l.pose ? pose_doc(*l.pose) : Doc());
    d.set("frame", l.frame);
  } else {
    d.set("state", Doc()).set("last_seen", Doc());
  }
  Doc open = Doc::list();
  for (const auto& a : o.open_alerts) open.add(alert_doc(a));
  d.set("open_alerts", std::move(open));
  return d;
}

Doc map_doc(const SemanticMap& map) {
  const MapCounts c = map.counts();
  Doc counts = Doc::map();
  counts.set("frames", c.frames).set("skipped_frames", c.skipped).set("observations", c.observations);
  counts.set("alerts", c.alerts).set("open_alerts", c.open_alerts);
  Doc objects = Doc::list();
  for (const auto& o : map.objects()) objects.add(object_doc(o));
  Doc alerts = Doc::list();
  for (const auto& a : map.alerts()) alerts.add(alert_doc(a));
  Doc d = Doc::map();
  d.set("format", "cbostm-semantic-map").set("schema_version", map.schema_version());
  d.set("exported_at", iso8601_utc(static_cast<double>(std::time(nullptr))));
  d.set("counts", std::move(counts)).set("objects", std::move(objects)).set("alerts", std::move(alerts));
  return d;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace

MapExportFormat map_export_format_from_string(std::string_view name) {
  if (name == "json") return MapExportFormat::json;
  if (name == "yaml") return MapExportFormat::yaml;
  if (name == "csv") return MapExportFormat::csv;
  throw Error(fmt::format("export format '{}' is not json, yaml or csv", name));
}

std::string iso8601_utc(double unix_seconds) {
  const double whole = std::floor(unix_seconds);
  auto ms = static_cast<int>(std::lround((unix_seconds - whole) * 1000.0));
  auto t = static_cast<std::time_t>(whole);
  if (ms == 1000) {
    ms = 0;
    ++t;
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf, ms);
}

std::vector<Prediction> map_predictions(const SemanticMap& map) {
  std::vector<Prediction> out;
  map.for_each_observation([&](const MapObservation& o) {
    if (o.truth.empty()) return;
    out.push_back({o.frame, o.object_id, o.model, o.truth, o.label, o.score});
  });
  return out;
}

std::string map_export(const SemanticMap& map, MapExportFormat format) {
  if (format == MapExportFormat::csv) {
    // The columns of write_predictions_csv, streamed: a long run's map holds many observations. Then
    // the robot (cboscan metrics reads columns by name and passes over it).
    std::string s = "file,object,model,truth,predicted,score,robot\n";
    map.for_each_observation([&](const MapObservation& o) {
      if (o.truth.empty()) return;
      s += fmt::format("{},{},{},{},{},{:.6f},{}\n", csv_field(o.frame), csv_field(o.object_id), csv_field(o.model),
                       csv_field(o.truth), csv_field(o.label), o.score, csv_field(o.robot));
    });
    return s;
  }
  const Doc d = map_doc(map);
  return format == MapExportFormat::json ? map_detail::to_json(d) + "\n" : map_detail::to_yaml(d);
}

void write_map_export(const SemanticMap& map, MapExportFormat format, const std::filesystem::path& path) {
  write_file_atomically(path, map_export(map, format));
}

std::string map_object_json(const MapObject& o) { return map_detail::to_json(object_doc(o)); }
std::string map_alert_json(const MapAlert& a) { return map_detail::to_json(alert_doc(a)); }
std::string map_observation_json(const MapObservation& o) { return map_detail::to_json(observation_doc(o)); }

std::string site_alert_json(const SiteAlert& a) {
  Doc d = Doc::map();
  d.set("object", a.object_id).set("kind", a.kind).set("raised", a.raised).set("raised_time", iso8601_utc(a.raised));
  d.set("cleared", a.cleared ? Doc(*a.cleared) : Doc());
  d.set("cleared_time", a.cleared ? Doc(iso8601_utc(*a.cleared)) : Doc());
  Doc robots = Doc::list();
  for (const auto& r : a.robots) robots.add(r);
  d.set("robots", robots).set("alerts", ids(a.alerts)).set("detail", a.detail);
  return map_detail::to_json(d);
}

std::string alert_event_json(const AlertEvent& e, const std::string& model, const std::string& frame) {
  Doc d = Doc::map();
  d.set("event", to_string(e.type)).set("object", e.object_id).set("model", model).set("kind", to_string(e.kind));
  d.set("stamp", e.stamp).set("time", iso8601_utc(e.stamp)).set("robot", e.robot).set("state", e.state);
  d.set("detail", e.detail).set("observations", ids(e.evidence)).set("frame", frame);
  return map_detail::to_json(d);
}

}  // namespace cbostm
