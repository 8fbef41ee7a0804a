// cboscan map: read the semantic map a patrol keeps (docs/semantic-map.md).
#include "commands.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/map/map_export.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/map/site_alerts.hpp>

#include <fmt/core.h>
#include <fmt/format.h>

#include <memory>

namespace cboscan {
namespace {

struct MapOptions {
  std::string map;
  bool json = false;
  bool open = false;
  bool per_robot = false;
  std::string object;
  std::size_t limit = 0;
  std::string format = "json";
  std::string out;
};

std::string when(double stamp) { return cbostm::iso8601_utc(stamp).substr(0, 19) + "Z"; }

// What the frame saw of the area, where something hid part of it.
std::string sight_note(const cbostm::MapObservation& o) {
  std::string s = fmt::format("{:.0f} % of the area hidden", 100.0 * *o.hidden_share);
  if (o.blocker_depth) s += fmt::format(" by something {:.2f} m from the sensor", *o.blocker_depth);
  return s;
}

void show(const MapOptions& o) {
  const cbostm::SemanticMap map(o.map, cbostm::SemanticMap::Access::read_only);
  const auto objects = map.objects();
  if (o.json) {
    for (const auto& obj : objects) fmt::print("{}\n", cbostm::map_object_json(obj));
    return;
  }
  fmt::print("{:<20} {:<13} {:<12} {:<12} {:>6}  {:<21} {:<6} {}\n", "object", "model", "state", "label", "score",
             "last seen (UTC)", "robot", "open alerts");
  const bool central = !map.fleet_robots().empty();
  for (const auto& obj : objects) {
    std::string alerts;
    if (central) {
      // Several robots' open alerts of one kind are one alert of the site.
      for (const auto& a : cbostm::site_alerts(obj.open_alerts))
        alerts += fmt::format("{}{} since {} by {}", alerts.empty() ? "" : ", ", a.kind, when(a.raised),
                              fmt::join(a.robots, ","));
    } else {
      for (const auto& a : obj.open_alerts) alerts += (alerts.empty() ? "" : ", ") + a.kind + " since " + when(a.raised);
    }
    if (!obj.last) {
      fmt::print("{:<20} {:<13} {:<12} {:<12} {:>6}  {:<21} {:<6} {}\n", obj.id, obj.model, "-", "-", "-", "never", "-",
                 alerts.empty() ? "-" : alerts);
      continue;
    }
    const auto& l = *obj.last;
    fmt::print("{:<20} {:<13} {:<12} {:<12} {:>6.3f}  {:<21} {:<6} {}\n", obj.id, obj.model, l.state, l.label, l.score,
               when(l.stamp), l.robot, alerts.empty() ? "-" : alerts);
    if (l.pose) {
      const auto& t = l.pose->W_T_O.translation();
      fmt::print("{:<20} pose xyz [{:.3f}, {:.3f}, {:.3f}] fitness {:.2f}\n", "", t.x(), t.y(), t.z(), l.pose->fitness);
    }
    if (l.hidden_share && *l.hidden_share > 0.0) fmt::print("{:<20} {}\n", "", sight_note(l));
  }
  const auto c = map.counts();
  fmt::print("{} frames ({} skipped), {} observations, {} alerts ({} open)\n", c.frames, c.skipped, c.observations,
             c.alerts, c.open_alerts);
}

void history(const MapOptions& o) {
  const cbostm::SemanticMap map(o.map, cbostm::SemanticMap::Access::read_only);
  bool known = false;
  for (const auto& obj : map.objects()) known = known || obj.id == o.object;
  if (!known) throw cbostm::Error(fmt::format("{}: no object '{}' in the map", o.map, o.object));
  for (const auto& h : map.history(o.object, o.limit)) {
    if (o.json) {
      fmt::print("{}\n", cbostm::map_observation_json(h));
      continue;
    }
    fmt::print("{}  {:<6} {:<12} {:<12} score {:.3f}", when(h.stamp), h.robot, h.state, h.label, h.score);
    if (!h.runner_up.empty()) fmt::print("  runner-up {} {:.3f}", h.runner_up, h.runner_up_score);
    if (h.rejected) fmt::print("  (rejected)");
    if (h.hidden_share && *h.hidden_share > 0.0) fmt::print("  {}", sight_note(h));
    if (!h.truth.empty() && h.truth != h.label) fmt::print("  truth {}", h.truth);
    fmt::print("  {}\n", h.frame);
  }
}

// A central map's site-wide view: one alert per object and kind however many robots saw it.
void site_alerts(const MapOptions& o, const cbostm::SemanticMap& map) {
  for (const auto& a : cbostm::site_alerts(map.alerts(false, o.object))) {
    if (o.open && a.cleared) continue;
    if (o.json) {
      fmt::print("{}\n", cbostm::site_alert_json(a));
      continue;
    }
    fmt::print("{:<20} {:<16} raised {}", a.object_id, a.kind, when(a.raised));
    if (a.cleared) fmt::print("  cleared {}", when(*a.cleared));
    else fmt::print("  OPEN");
    fmt::print("  by {} ({} alert{})  {}\n", fmt::join(a.robots, ","), a.alerts.size(), a.alerts.size() == 1 ? "" : "s",
               a.detail);
  }
}

void alerts(const MapOptions& o) {
  const cbostm::SemanticMap map(o.map, cbostm::SemanticMap::Access::read_only);
  if (!o.per_robot && !map.fleet_robots().empty()) {
    site_alerts(o, map);
    return;
  }
  for (const auto& a : map.alerts(o.open, o.object)) {
    if (o.json) {
      fmt::print("{}\n", cbostm::map_alert_json(a));
      continue;
    }
    fmt::print("#{:<5} {:<20} {:<16} raised {} by {:<4}", a.id, a.object_id, a.kind, when(a.raised), a.raised_robot);
    if (a.cleared) fmt::print("  cleared {} by {:<4}", when(*a.cleared), a.cleared_robot);
    else fmt::print("  OPEN");
    fmt::print("  {}\n", a.detail);
  }
}

void export_map(const MapOptions& o) {
  const cbostm::SemanticMap map(o.map, cbostm::SemanticMap::Access::read_only);
  const auto format = cbostm::map_export_format_from_string(o.format);
  if (o.out.empty() || o.out == "-") {
    fmt::print("{}", cbostm::map_export(map, format));
    return;
  }
  cbostm::write_map_export(map, format, o.out);
}

CLI::App* with_map(CLI::App* cmd, MapOptions& o) {
  cmd->add_option("--map", o.map, "Semantic map (SQLite database written by cboscan patrol)")->required()->check(CLI::ExistingFile);
  return cmd;
}

}  // namespace

void add_map_command(CLI::App& app) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand("map", "Read the semantic map: objects, observations, alerts");
  cmd->require_subcommand(1);

  CLI::App* s = with_map(cmd->add_subcommand("show", "The current state of every object and its open alerts"), *o);
  s->add_flag("--json", o->json, "One JSON object per line and object");
  s->callback([o] { show(*o); });

  CLI::App* h = with_map(cmd->add_subcommand("history", "Every observation of one object, oldest first"), *o);
  h->add_option("object", o->object, "Object id")->required();
  h->add_option("--limit", o->limit, "Only the newest N observations (0 = all)")->capture_default_str();
  h->add_flag("--json", o->json, "One JSON object per line and observation");
  h->callback([o] { history(*o); });

  CLI::App* a = with_map(cmd->add_subcommand("alerts", "Every alert, oldest first"), *o);
  a->add_flag("--open", o->open, "Only alerts not yet cleared");
  a->add_option("--object", o->object, "Only this object's alerts");
  a->add_flag("--json", o->json, "One JSON object per line and alert");
  a->add_flag("--per-robot", o->per_robot,
              "A central map (cboscan fleet serve): each robot's alerts, not the site-wide view that merges them");
  a->callback([o] { alerts(*o); });

  CLI::App* e = with_map(cmd->add_subcommand("export", "The map as a file: json or yaml, or csv predictions for metrics"), *o);
  e->add_option("--format", o->format, "json | yaml | csv (observations with a truth label: cboscan metrics reads it)")
      ->capture_default_str();
  e->add_option("--out", o->out, "Output file, written atomically (default: stdout)");
  e->callback([o] { export_map(*o); });
}

}  // namespace cboscan
