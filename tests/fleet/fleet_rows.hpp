#pragma once
// The rows a central map must hold, as the robots' maps hold them: frames, observations, alerts and
// the observations behind each alert, each row as text with every real in full (quote(): round
// trip), so two maps compare row by row. Ids are left out: they are each database's own.
#include "../map/map_rows.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace cbostm::test {

struct MapRows {
  std::vector<std::string> frames, observations, alerts, evidence;
  bool operator==(const MapRows&) const = default;
};

inline MapRows map_rows(const std::filesystem::path& db) {
  MapRows r;
  r.frames = rows(db, "SELECT robot, path, quote(stamp), status, reason FROM frames");
  r.observations = rows(db,
                        "SELECT o.robot, f.path, quote(o.stamp), o.object_id, o.label, o.state, quote(o.score), o.runner_up, "
                        "quote(o.runner_up_score), o.rejected, o.points, o.truth, quote(o.x), quote(o.y), quote(o.z), "
                        "quote(o.roll), quote(o.pitch), quote(o.yaw), quote(o.fitness), quote(o.rmse), quote(o.angle_deg), "
                        "quote(o.seen_share), quote(o.hidden_share), quote(o.blocker_depth) "
                        "FROM observations o JOIN frames f ON f.id = o.frame_id");
  r.alerts = rows(db,
                  "SELECT object_id, kind, quote(raised), raised_robot, detail, quote(cleared), cleared_robot, cleared_detail "
                  "FROM alerts");
  r.evidence = rows(db,
                    "SELECT a.object_id, a.kind, quote(a.raised), e.role, f.path, o.object_id FROM alert_observations e "
                    "JOIN alerts a ON a.id = e.alert_id JOIN observations o ON o.id = e.observation_id "
                    "JOIN frames f ON f.id = o.frame_id");
  for (auto* v : {&r.frames, &r.observations, &r.alerts, &r.evidence}) std::sort(v->begin(), v->end());
  return r;
}

// The rows of several maps together (the central map must hold exactly these).
inline MapRows union_of(const std::vector<std::filesystem::path>& maps) {
  MapRows u;
  for (const auto& m : maps) {
    const MapRows r = map_rows(m);
    u.frames.insert(u.frames.end(), r.frames.begin(), r.frames.end());
    u.observations.insert(u.observations.end(), r.observations.begin(), r.observations.end());
    u.alerts.insert(u.alerts.end(), r.alerts.begin(), r.alerts.end());
    u.evidence.insert(u.evidence.end(), r.evidence.begin(), r.evidence.end());
  }
  for (auto* v : {&u.frames, &u.observations, &u.alerts, &u.evidence}) std::sort(v->begin(), v->end());
  return u;
}

}  // namespace cbostm::test
