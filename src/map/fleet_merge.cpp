// The central side of the fleet: one robot's message merged into the central map in one
// transaction with the robot's last seq, or refused and counted (docs/fleet.md).
#include <cbostm/map/fleet_message.hpp>
#include <cbostm/map/semantic_map.hpp>

#include "map/fleet_columns.hpp"
#include "map/map_db.hpp"
#include "map/sqlite_util.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <ctime>
#include <stdexcept>
#include <type_traits>

namespace cbostm {

using map_detail::ColumnType;
using map_detail::exec;
using map_detail::Statement;

const char* to_string(FleetMerge::Status s) {
  switch (s) {
    case FleetMerge::Status::merged: return "merged";
    case FleetMerge::Status::duplicate: return "duplicate";
    case FleetMerge::Status::out_of_order: return "out_of_order";
    case FleetMerge::Status::rejected: return "rejected";
  }
  return "?";
}

namespace {

// A message that is not one a robot of this site could have sent: refused, never merged.
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string text(const YAML::Node& n, const char* key) {
  const YAML::Node v = n[key];
  if (!v.IsDefined()) return {};
  if (!v.IsScalar()) throw Refused(fmt::format("'{}' is not a text", key));
  return v.as<std::string>();
}

template <typename T>
T number(const YAML::Node& n, const char* key) {
  const YAML::Node v = n[key];
  if (!v.IsDefined() || !v.IsScalar()) throw Refused(fmt::format("'{}' missing or not a number", key));
  T x{};
  try {
    x = v.as<T>();
  } catch (const YAML::Exception&) {
    throw Refused(fmt::format("'{}' is not a number", key));
  }
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(x)) throw Refused(fmt::format("'{}' is not a finite number", key));
  return x;
}

// What a refused message said, fit for a log line and the map: bytes outside printable ASCII are '?'.
std::string printable(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return s.size() > 200 ? s.substr(0, 200) + "..." : s;
}

// Binds columns[i] to parameter first + i from the message's keys.
template <std::size_t N>
void bind_columns(Statement& s, int first, const YAML::Node& n, const std::array<map_detail::FleetColumn, N>& columns) {
  for (std::size_t i = 0; i < N; ++i) {
    const auto& col = columns[i];
    const int p = first + static_cast<int>(i);
    const YAML::Node v = n[col.key];
    if (!v.IsDefined() || v.IsNull()) {
      if (col.type == ColumnType::text) s.bind(p, std::string());
      else if (col.type == ColumnType::integer) s.bind(p, std::int64_t{0});
      else if (col.nullable) s.bind_null(p);
      else throw Refused(fmt::format("'{}' missing", col.key));
      continue;
    }
    switch (col.type) {
      case ColumnType::text: s.bind(p, text(n, col.key)); break;
      case ColumnType::real: s.bind(p, number<double>(n, col.key)); break;
      case ColumnType::integer: s.bind(p, number<std::int64_t>(n, col.key)); break;
    }
  }
}

template <std::size_t N>
std::string names(const std::array<map_detail::FleetColumn, N>& columns) {
  std::string out;
  for (const auto& c : columns) out += fmt::format(", {}", c.column);
  return out;
}

std::string parameters(int first, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += fmt::format(", ?{}", first + static_cast<int>(i));
  return out;
}

// n[key] if it is a list, else an empty one (yaml-cpp throws on asking an absent key its type).
YAML::Node list(const YAML::Node& n, const char* key) {
  const YAML::Node v = n[key];
  if (!v.IsDefined()) return YAML::Node(YAML::NodeType::Sequence);
  if (!v.IsSequence()) throw Refused(fmt::format("'{}' is not a list", key));
  return v;
}

// The observations of frame `frame_id` of robot `source` (0: a frame the map holds: only checked).
void merge_observations(sqlite3* db, const std::filesystem::path& file, const std::string& source, const YAML::Node& f,
                        const YAML::Node& observations, const Site* site, std::int64_t frame_id) {
  using map_detail::kFleetObservationColumns;
  const double stamp = number<double>(f, "t");
  const std::string frame_robot = text(f, "r");
  Statement object(db, file, "INSERT OR IGNORE INTO objects (id, model, area) VALUES (?1, ?2, '')");
  Statement add(db, file,
                ("INSERT INTO observations (frame_id, stamp, robot" + names(kFleetObservationColumns) +
                 ") VALUES (?1, ?2, ?3" + parameters(4, kFleetObservationColumns.size()) + ")")
                    .c_str());
  Statement remote(db, file,
                   "INSERT OR REPLACE INTO fleet_observations (source, remote_id, observation_id) VALUES (?1, ?2, ?3)");
  for (const YAML::Node& o : observations) {
    if (!o.IsMap()) throw Refused("an observation that is not an object");
    const std::string id = text(o, "o");
    if (site && !site->find_object(id))
      throw Refused(fmt::format("object '{}' is not in the site file {}", id, site->path.string()));
    if (frame_id == 0) continue;
    object.bind(1, id).bind(2, text(o, "m"));
    object.run();
    add.bind(1, frame_id).bind(2, stamp).bind(3, frame_robot);
    bind_columns(add, 4, o, kFleetObservationColumns);
    add.run();
    remote.bind(1, source).bind(2, number<std::int64_t>(o, "id"));
    remote.bind(3, static_cast<std::int64_t>(sqlite3_last_insert_rowid(db)));
    remote.run();
  }
}

// One alert event of robot `source`: a raise adds its alert, a clear closes that robot's open one.
void merge_alert_event(sqlite3* db, const std::filesystem::path& file, const std::string& source, const YAML::Node& a) {
  if (!a.IsMap()) throw Refused("an alert event that is not an object");
  const std::string type = text(a, "e"), id = text(a, "o"), kind = text(a, "k");
  try {
    (void)anomaly_kind_from_string(kind);
  } catch (const Error&) {
    throw Refused(fmt::format("alert kind '{}'", kind));
  }
  std::int64_t alert = 0;
  if (type == "raised") {
    Statement s(db, file,
                "INSERT INTO alerts (object_id, kind, raised, raised_robot, detail, source) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    s.bind(1, id).bind(2, kind).bind(3, number<double>(a, "t")).bind(4, text(a, "r")).bind(5, text(a, "d"));
    s.bind(6, source);
    s.run();
    alert = static_cast<std::int64_t>(sqlite3_last_insert_rowid(db));
  } else if (type == "cleared") {
    Statement find(db, file,
                   "SELECT id FROM alerts WHERE source = ?1 AND object_id = ?2 AND kind = ?3 AND cleared IS NULL "
                   "ORDER BY id DESC LIMIT 1");
    find.bind(1, source).bind(2, id).bind(3, kind);
    if (!find.step()) throw Refused(fmt::format("clears a {} alert of {} that is not open", kind, id));
    alert = find.int64(0);
    Statement s(db, file, "UPDATE alerts SET cleared = ?2, cleared_robot = ?3, cleared_detail = ?4 WHERE id = ?1");
    s.bind(1, alert).bind(2, number<double>(a, "t")).bind(3, text(a, "r")).bind(4, text(a, "d"));
    s.run();
  } else {
    throw Refused(fmt::format("alert event '{}'", type));
  }
  // The observations behind it, by the central map's ids (ones it never merged are left out).
  Statement link(db, file,
                 "INSERT OR IGNORE INTO alert_observations (alert_id, observation_id, role) SELECT ?1, "
                 "observation_id, ?3 FROM fleet_observations WHERE source = ?4 AND remote_id = ?2");
  for (const YAML::Node& e : list(a, "by")) {
    if (!e.IsScalar()) throw Refused("alert evidence that is not an id");
    link.bind(1, alert).bind(2, e.as<std::int64_t>()).bind(3, type).bind(4, source);
    link.run();
  }
}

double now() { return static_cast<double>(std::time(nullptr)); }

}  // namespace

FleetMerge SemanticMap::merge_fleet_message(const std::string& topic, const std::string& topic_robot,
                                            const std::string& payload, const Site* site) {
  using map_detail::kFleetFrameColumns;
  FleetMerge out;
  out.robot = topic_robot;
  sqlite3* db = db_->conn;
  try {
    if (payload.size() > kMaxFleetPayload)
      throw Refused(fmt::format("{} bytes, more than the {} a message may have", payload.size(), kMaxFleetPayload));
    YAML::Node loaded;
    try {
      loaded = YAML::Load(payload);
    } catch (const YAML::Exception& e) {
      throw Refused(fmt::format("not JSON: {}", e.msg));
    }
    const YAML::Node& m = loaded;
    if (!loaded.IsDefined() || !m.IsMap() || !m["v"].IsDefined()) throw Refused("not a cbostm fleet message (no \"v\")");
    if (const auto v = number<std::int64_t>(m, "v"); v != kFleetMessageVersion)
      throw Refused(fmt::format("version {}; this server reads version {}", v, kFleetMessageVersion));
    const std::string robot = text(m, "robot");
    out.seq = number<std::int64_t>(m, "seq");
    const auto base = number<std::int64_t>(m, "base");
    const std::string map_id = text(m, "map");
    if (robot != topic_robot) throw Refused(fmt::format("robot '{}' on the topic of '{}'", robot, topic_robot));
    if (site && !site->robots.empty()) {
      bool known = false;
      for (const auto& r : site->robots) known = known || r.name == robot;
      if (!known) throw Refused(fmt::format("robot '{}' is not in the site file {}", robot, site->path.string()));
    }
    if (out.seq < 1 || base < 1 || base > out.seq) throw Refused(fmt::format("seq {} with base {}", out.seq, base));
    const YAML::Node f = m["f"];
    if (!f.IsDefined() || !f.IsMap()) throw Refused("no frame (\"f\")");

    // A savepoint, not a transaction: alone it is one, and inside merge_fleet_messages' it undoes
    // only this message.
    exec(db, path_, "SAVEPOINT fleet_message");
    try {
      [&] {  // a function of its own, so that a copy or a gap can return early
        try {
          // Where this robot's sequence stands: a map the server has not heard of starts at its base.
          std::int64_t last = base - 1;
          {
            Statement r(db, path_, "SELECT map_id, last_seq FROM fleet_robots WHERE robot = ?1");
            r.bind(1, robot);
            if (r.step() && r.text(0) == map_id) last = r.int64(1);
          }
          out.last_seq = last;
          if (out.seq <= last) {
            out.status = FleetMerge::Status::duplicate;
            return;
          }
          if (out.seq > last + 1) {
            out.status = FleetMerge::Status::out_of_order;
            out.reason = fmt::format("seq {} while {} is the next", out.seq, last + 1);
            return;
          }
          out.status = FleetMerge::Status::merged;
          const std::string status = text(f, "st").empty() ? "ok" : text(f, "st");
          if (status != "ok" && status != "skipped") throw Refused(fmt::format("frame status '{}'", status));
          Statement seen(db, path_, "SELECT 1 FROM frames WHERE source = ?1 AND path = ?2 AND stamp = ?3");
          seen.bind(1, robot).bind(2, text(f, "path")).bind(3, number<double>(f, "t"));
          // The same frame from a new map of the robot (patrolled again on the same inputs): known.
          const bool known_frame = seen.step();
          if (known_frame) out.status = FleetMerge::Status::duplicate;
          std::int64_t frame_id = 0;
          if (!known_frame) {
            Statement add(db, path_,
                          ("INSERT INTO frames (source" + names(kFleetFrameColumns) + ") VALUES (?1" +
                           parameters(2, kFleetFrameColumns.size()) + ")")
                              .c_str());
            add.bind(1, robot);
            bind_columns(add, 2, f, kFleetFrameColumns);
            add.bind(5, status);
            add.run();
            frame_id = sqlite3_last_insert_rowid(db);
          }
          merge_observations(db, path_, robot, f, list(m, "obs"), site, known_frame ? 0 : frame_id);
          if (!known_frame)
            for (const YAML::Node& a : list(m, "al")) merge_alert_event(db, path_, robot, a);
          Statement r(db, path_,
                      "INSERT INTO fleet_robots (robot, map_id, last_seq, merged, updated) VALUES (?1, ?2, ?3, 1, ?4) "
                      "ON CONFLICT (robot) DO UPDATE SET merged = CASE WHEN map_id = ?2 THEN merged + 1 ELSE 1 END, "
                      "map_id = ?2, last_seq = ?3, updated = ?4");
          r.bind(1, robot).bind(2, map_id).bind(3, out.seq).bind(4, now());
          r.run();
          out.last_seq = out.seq;
        } catch (const Error& e) {
          // A row the map's constraints refuse (the checks above should leave none): the message's fault.
          if ((sqlite3_errcode(db) & 0xff) == SQLITE_CONSTRAINT)
            throw Refused(fmt::format("refused by the map: {}", e.what()));
          throw;
        }
      }();
      exec(db, path_, "RELEASE fleet_message");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK TO fleet_message", nullptr, nullptr, nullptr);
      sqlite3_exec(db, "RELEASE fleet_message", nullptr, nullptr, nullptr);
      throw;
    }
  } catch (const std::exception& e) {
    const bool refused = dynamic_cast<const Refused*>(&e) != nullptr || dynamic_cast<const YAML::Exception*>(&e);
    if (!refused) throw;  // the central map cannot be written: not the message's fault
    out.status = FleetMerge::Status::rejected;
    out.reason = printable(e.what());
    Statement s(db, path_,
                "INSERT INTO fleet_rejected (first_received, last_received, topic, robot, seq, reason) VALUES (?1, ?1, "
                "?2, ?3, ?4, ?5) ON CONFLICT (topic, robot, seq, reason) DO UPDATE SET count = count + 1, "
                "last_received = ?1");
    s.bind(1, now()).bind(2, topic).bind(3, topic_robot).bind(4, out.seq).bind(5, out.reason);
    s.run();  // its own commit, or part of the batch's
  }
  return out;
}

std::vector<FleetMerge> SemanticMap::merge_fleet_messages(const std::vector<FleetIncoming>& batch, const Site* site) {
  std::vector<FleetMerge> out;
  transaction([&] {
    out.clear();
    for (const FleetIncoming& m : batch) out.push_back(merge_fleet_message(m.topic, m.robot, m.payload, site));
  });
  return out;
}

std::vector<FleetRobot> SemanticMap::fleet_robots() const {
  std::vector<FleetRobot> out;
  Statement s(db_->conn, path_, "SELECT robot, last_seq, merged, updated FROM fleet_robots ORDER BY robot");
  while (s.step()) out.push_back({s.text(0), s.int64(1), s.int64(2), s.real(3)});
  return out;
}

std::size_t SemanticMap::fleet_rejected() const {
  Statement s(db_->conn, path_, "SELECT coalesce(sum(count), 0) FROM fleet_rejected");
  return s.step() ? static_cast<std::size_t>(s.int64(0)) : 0;
}

}  // namespace cbostm
