// The robot side of the fleet: the outbox a patrol fills in each frame's transaction, the message
// body it queues, and the publisher's view of it (docs/fleet.md).
#include <cbostm/map/fleet_message.hpp>
#include <cbostm/map/map_outbox.hpp>

#include "map/fleet_columns.hpp"
#include "map/map_db.hpp"
#include "map/sqlite_util.hpp"
#include "util/json.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <random>

namespace cbostm {

using map_detail::ColumnType;
using map_detail::Statement;

namespace {

std::string quoted(const std::string& s) {
  std::string out(1, '"');  // appended, not `"\"" + ...`: GCC 12 warns wrongly (-Wrestrict) on that
  out += json_escape(s);
  out += '"';
  return out;
}

// Doubles as the shortest text that reads back to the same bits: the central map's rows equal the robot's.
std::string number(double v) { return fmt::format("{}", v); }

// `"key":value` for each column of `row` from column `first` on; '', 0 (integers) and NULL are left out.
template <std::size_t N>
std::string fields(const Statement& row, int first, const std::array<map_detail::FleetColumn, N>& columns) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    const int c = first + static_cast<int>(i);
    const auto& col = columns[i];
    std::string value;
    if (row.is_null(c)) continue;
    switch (col.type) {
      case ColumnType::text:
        if (row.text(c).empty()) continue;
        value = quoted(row.text(c));
        break;
      case ColumnType::real: value = number(row.real(c)); break;
      case ColumnType::integer:
        if (row.int64(c) == 0) continue;
        value = fmt::format("{}", row.int64(c));
        break;
    }
    out += fmt::format("{}\"{}\":{}", out.empty() ? "" : ",", col.key, value);
  }
  return out;
}

template <std::size_t N>
std::string column_list(const char* table, const std::array<map_detail::FleetColumn, N>& columns) {
  std::string out;
  for (const auto& c : columns) out += fmt::format(", {}.{}", table, c.column);
  return out;
}

std::string setting(sqlite3* db, const std::filesystem::path& file, const std::string& name) {
  Statement s(db, file, "SELECT value FROM settings WHERE name = ?1");
  s.bind(1, name);
  return s.step() ? s.text(0) : std::string();
}

}  // namespace

std::string fleet_payload(const std::string& robot, const std::string& map_id, std::int64_t seq, std::int64_t base,
                          const std::string& body) {
  return fmt::format("{{\"v\":{},\"robot\":{},\"map\":{},\"seq\":{},\"base\":{},{}}}", kFleetMessageVersion,
                     quoted(robot), quoted(map_id), seq, base, body);
}

void SemanticMap::enable_outbox() {
  if (outbox_enabled()) return;
  std::random_device rd;
  const std::string id = fmt::format("{:08x}{:08x}", rd(), rd());
  transaction([&] {
    Statement s(db_->conn, path_, "INSERT OR IGNORE INTO settings (name, value) VALUES (?1, ?2)");
    s.bind(1, std::string("outbox")).bind(2, std::string("on"));
    s.run();
    s.bind(1, std::string("map_id")).bind(2, id);
    s.run();
  });
}

bool SemanticMap::outbox_enabled() const { return setting(db_->conn, path_, "outbox") == "on"; }

std::string SemanticMap::map_id() const { return setting(db_->conn, path_, "map_id"); }

std::int64_t SemanticMap::queue_frame_message(std::int64_t frame_id, const std::vector<AlertEvent>& events) {
  using map_detail::kFleetFrameColumns;
  using map_detail::kFleetObservationColumns;
  Statement frame(db_->conn, path_,
                  ("SELECT f.id" + column_list("f", kFleetFrameColumns) + " FROM frames f WHERE f.id = ?1").c_str());
  frame.bind(1, frame_id);
  if (!frame.step()) throw Error(fmt::format("{}: no frame {} to queue", path_.string(), frame_id));
  std::string body = "\"f\":{" + fields(frame, 1, kFleetFrameColumns) + "}";

  Statement obs(db_->conn, path_,
                ("SELECT o.id, m.model" + column_list("o", kFleetObservationColumns) +
                 " FROM observations o JOIN objects m ON m.id = o.object_id WHERE o.frame_id = ?1 ORDER BY o.id")
                    .c_str());
  obs.bind(1, frame_id);
  std::string list;
  while (obs.step())
    list += fmt::format("{}{{\"id\":{},\"m\":{},{}}}", list.empty() ? "" : ",", obs.int64(0), quoted(obs.text(1)),
                        fields(obs, 2, kFleetObservationColumns));
  if (!list.empty()) body += ",\"obs\":[" + list + "]";

  std::string alerts;
  for (const AlertEvent& e : events) {
    std::string evidence;
    for (const std::int64_t id : e.evidence) evidence += fmt::format("{}{}", evidence.empty() ? "" : ",", id);
    alerts += fmt::format("{}{{\"e\":\"{}\",\"o\":{},\"k\":\"{}\",\"t\":{},\"r\":{}{},\"by\":[{}]}}",
                          alerts.empty() ? "" : ",", to_string(e.type), quoted(e.object_id), to_string(e.kind),
                          number(e.stamp), quoted(e.robot), e.detail.empty() ? "" : ",\"d\":" + quoted(e.detail),
                          evidence);
  }
  if (!alerts.empty()) body += ",\"al\":[" + alerts + "]";

  Statement add(db_->conn, path_, "INSERT INTO outbox (frame_id, body) VALUES (?1, ?2)");
  add.bind(1, frame_id).bind(2, body);
  add.run();
  return sqlite3_last_insert_rowid(db_->conn);
}

struct MapOutbox::Db {
  sqlite3* conn = nullptr;
  ~Db() { sqlite3_close_v2(conn); }
};

MapOutbox::MapOutbox(const std::filesystem::path& map) : path_(map), db_(std::make_unique<Db>()) {
  if (sqlite3_open_v2(map.c_str(), &db_->conn, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK)
    map_detail::fail(db_->conn, map, "cannot open the map's outbox");
  sqlite3_busy_timeout(db_->conn, 10000);  // the patrol's commit takes milliseconds; wait for it
  Statement v(db_->conn, path_, "PRAGMA user_version");
  if (!v.step() || v.int64(0) < 5)
    throw Error(fmt::format("{}: no outbox (map schema version {} < 5)", map.string(), v.int64(0)));
}

MapOutbox::~MapOutbox() = default;

std::vector<OutboxMessage> MapOutbox::after(std::int64_t seq, std::size_t limit) const {
  Statement s(db_->conn, path_, "SELECT seq, body FROM outbox WHERE seq > ?1 ORDER BY seq LIMIT ?2");
  s.bind(1, seq).bind(2, static_cast<std::int64_t>(limit));
  std::vector<OutboxMessage> out;
  while (s.step()) out.push_back({s.int64(0), s.text(1)});
  return out;
}

std::int64_t MapOutbox::first() const {
  Statement s(db_->conn, path_, "SELECT min(seq) FROM outbox");
  return s.step() && !s.is_null(0) ? s.int64(0) : 0;
}

std::size_t MapOutbox::size() const {
  Statement s(db_->conn, path_, "SELECT count(*) FROM outbox");
  return s.step() ? static_cast<std::size_t>(s.int64(0)) : 0;
}

std::string MapOutbox::map_id() const { return setting(db_->conn, path_, "map_id"); }

void MapOutbox::acknowledge(std::int64_t seq) {
  Statement s(db_->conn, path_, "DELETE FROM outbox WHERE seq <= ?1");
  s.bind(1, seq);
  s.run();
}

}  // namespace cbostm
