#include "map/map_schema.hpp"

#include "map/sqlite_util.hpp"

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <array>
#include <string>

namespace cbostm::map_detail {
namespace {

// Version 1: objects, frames, observations, alerts and the detector's tracks.
constexpr const char* kV1 = R"sql(
CREATE TABLE objects (
  id TEXT PRIMARY KEY,
  model TEXT NOT NULL,
  area TEXT NOT NULL,
  expected_state TEXT NOT NULL DEFAULT ''
);
CREATE TABLE frames (
  id INTEGER PRIMARY KEY,
  path TEXT NOT NULL,
  stamp REAL NOT NULL,
  robot TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL CHECK (status IN ('ok', 'skipped')),
  reason TEXT NOT NULL DEFAULT '',
  UNIQUE (path, stamp)
);
CREATE TABLE observations (
  id INTEGER PRIMARY KEY,
  frame_id INTEGER NOT NULL REFERENCES frames(id),
  object_id TEXT NOT NULL REFERENCES objects(id),
  stamp REAL NOT NULL,
  robot TEXT NOT NULL DEFAULT '',
  label TEXT NOT NULL,
  state TEXT NOT NULL,
  score REAL NOT NULL,
  runner_up TEXT NOT NULL DEFAULT '',
  runner_up_score REAL NOT NULL DEFAULT 0,
  rejected INTEGER NOT NULL DEFAULT 0,
  points INTEGER NOT NULL DEFAULT 0,
  x REAL, y REAL, z REAL, roll REAL, pitch REAL, yaw REAL,
  fitness REAL, rmse REAL, angle_deg REAL
);
CREATE INDEX observations_by_object ON observations(object_id, stamp);
CREATE TABLE alerts (
  id INTEGER PRIMARY KEY,
  object_id TEXT NOT NULL REFERENCES objects(id),
  kind TEXT NOT NULL,
  raised REAL NOT NULL,
  raised_robot TEXT NOT NULL DEFAULT '',
  detail TEXT NOT NULL DEFAULT '',
  cleared REAL,
  cleared_robot TEXT NOT NULL DEFAULT '',
  cleared_detail TEXT NOT NULL DEFAULT ''
);
CREATE INDEX alerts_by_object ON alerts(object_id, kind, cleared);
CREATE TABLE alert_observations (
  alert_id INTEGER NOT NULL REFERENCES alerts(id),
  observation_id INTEGER NOT NULL REFERENCES observations(id),
  role TEXT NOT NULL CHECK (role IN ('raised', 'cleared')),
  PRIMARY KEY (alert_id, observation_id, role)
);
CREATE TABLE tracks (
  object_id TEXT NOT NULL REFERENCES objects(id),
  kind TEXT NOT NULL,
  open INTEGER NOT NULL,
  streak INTEGER NOT NULL,
  evidence TEXT NOT NULL DEFAULT '',
  detail TEXT NOT NULL DEFAULT '',
  PRIMARY KEY (object_id, kind)
);
)sql";

// Version 2: the truth label of synthetic or hand-labelled frames (for `cboscan metrics` over a
// run), and the reference pose moved/rotated are measured from, kept across restarts.
constexpr const char* kV2 = R"sql(
ALTER TABLE observations ADD COLUMN truth TEXT NOT NULL DEFAULT '';
ALTER TABLE objects ADD COLUMN reference_pose TEXT NOT NULL DEFAULT '';
)sql";

// Version 3: work the patrol started and had not finished when its process died (crash-only
// patrol: docs/patrol.md). `subject` is "frame PATH @ STAMP" or "reference PATH SIZE MTIME"; a row
// is added, committed, before the work and deleted in the transaction that records its result.
constexpr const char* kV3 = R"sql(
CREATE TABLE attempts (
  subject TEXT PRIMARY KEY,
  count INTEGER NOT NULL,
  pid INTEGER NOT NULL,
  host TEXT NOT NULL DEFAULT '',
  started REAL NOT NULL
);
)sql";

// Version 4: what the frame saw of the area (docs/method.md#visibility): NULL where it could not
// tell (an unorganised frame, templates without sight) and in observations made before.
constexpr const char* kV4 = R"sql(
ALTER TABLE observations ADD COLUMN seen_share REAL;
ALTER TABLE observations ADD COLUMN hidden_share REAL;
ALTER TABLE observations ADD COLUMN blocker_depth REAL;
)sql";

// Version 5: the fleet (docs/fleet.md). `source` names the robot a row of a central map came from
// ('' = this map's own patrol), so frames are unique per source, key and stamp (the table is
// rebuilt: SQLite cannot drop a UNIQUE constraint). A robot's map gets its outbox (one message per
// committed frame, `seq` never reused) and its settings; a central map the last seq merged per
// robot, the robot's observation ids its alerts cite, and the messages it refused.
constexpr const char* kV5 = R"sql(
CREATE TABLE frames_v5 (
  id INTEGER PRIMARY KEY,
  path TEXT NOT NULL,
  stamp REAL NOT NULL,
  robot TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL CHECK (status IN ('ok', 'skipped')),
  reason TEXT NOT NULL DEFAULT '',
  source TEXT NOT NULL DEFAULT '',
  UNIQUE (source, path, stamp)
);
INSERT INTO frames_v5 (id, path, stamp, robot, status, reason) SELECT id, path, stamp, robot, status, reason FROM frames;
DROP TABLE frames;
ALTER TABLE frames_v5 RENAME TO frames;
ALTER TABLE alerts ADD COLUMN source TEXT NOT NULL DEFAULT '';
CREATE TABLE settings (
  name TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE outbox (
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  frame_id INTEGER NOT NULL REFERENCES frames(id),
  body TEXT NOT NULL
);
CREATE TABLE fleet_robots (
  robot TEXT PRIMARY KEY,
  map_id TEXT NOT NULL DEFAULT '',
  last_seq INTEGER NOT NULL,
  merged INTEGER NOT NULL DEFAULT 0,
  updated REAL NOT NULL
);
CREATE TABLE fleet_observations (
  source TEXT NOT NULL,
  remote_id INTEGER NOT NULL,
  observation_id INTEGER NOT NULL REFERENCES observations(id),
  PRIMARY KEY (source, remote_id)
);
CREATE TABLE fleet_rejected (
  id INTEGER PRIMARY KEY,
  first_received REAL NOT NULL,
  last_received REAL NOT NULL,
  topic TEXT NOT NULL,
  robot TEXT NOT NULL DEFAULT '',
  seq INTEGER NOT NULL DEFAULT 0,
  reason TEXT NOT NULL,
  count INTEGER NOT NULL DEFAULT 1,
  UNIQUE (topic, robot, seq, reason)
);
)sql";

constexpr std::array<const char*, 5> kMigrations = {kV1, kV2, kV3, kV4, kV5};

}  // namespace

int latest_schema_version() { return static_cast<int>(kMigrations.size()); }

int user_version(sqlite3* db, const std::filesystem::path& file) {
  Statement s(db, file, "PRAGMA user_version");
  return s.step() ? static_cast<int>(s.int64(0)) : 0;
}

void migrate(sqlite3* db, const std::filesystem::path& file) {
  // Rebuilding a table others refer to (version 5) needs the foreign keys off, which SQLite only
  // allows outside a transaction; they are checked before the commit instead.
  exec(db, file, "PRAGMA foreign_keys = OFF");
  exec(db, file, "BEGIN IMMEDIATE");
  try {
    const int from = user_version(db, file);
    if (from > latest_schema_version())
      throw Error(fmt::format("{}: map schema version {} is newer than this cbostm knows ({}); use a newer cbostm",
                              file.string(), from, latest_schema_version()));
    if (from == 0) {
      // Version 0 is an empty database; anything else in it means it is not ours.
      Statement tables(db, file, "SELECT count(*) FROM sqlite_master");
      if (tables.step() && tables.int64(0) > 0)
        throw Error(fmt::format("{}: an SQLite database but not a semantic map (no schema version)", file.string()));
    }
    for (int v = from; v < latest_schema_version(); ++v) {
      exec(db, file, kMigrations[static_cast<std::size_t>(v)]);
      exec(db, file, fmt::format("PRAGMA user_version = {}", v + 1).c_str());
    }
    Statement dangling(db, file, "PRAGMA foreign_key_check");
    if (dangling.step())
      throw Error(fmt::format("{}: migration would leave a row of {} pointing at nothing", file.string(),
                              dangling.text(0)));
    exec(db, file, "COMMIT");
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    exec(db, file, "PRAGMA foreign_keys = ON");
    throw;
  }
  exec(db, file, "PRAGMA foreign_keys = ON");
}

}  // namespace cbostm::map_detail
