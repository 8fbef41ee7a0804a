// The SQLite semantic map: schema version and migration, WAL, one transaction per frame, queries
// and the export files.
#include <cbostm/core/error.hpp>
#include <cbostm/map/map_export.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/map/semantic_map.hpp>

#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace {

using cbostm::AlertEvent;
using cbostm::AnomalyKind;
using cbostm::SemanticMap;

const char* kSite = R"(objects:
  - id: ext_1
    model: extinguisher
    area: { center: [0, 0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing]
    expect: { state: present }
  - id: door_1
    model: door
    area: { center: [0, 3, 1], size: [1, 1, 2] }
    grid: [7, 5, 10]
    labels: [closed, open]
    expect: { state: closed, during: ["20:00-07:00"] }
)";

// A direct look into the database, as another program would have it.
std::string query(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* c = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &c, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(c, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(c);
  std::string out;
  if (sqlite3_step(s) == SQLITE_ROW) {
    const auto* t = sqlite3_column_text(s, 0);
    out = t ? reinterpret_cast<const char*>(t) : "";
  }
  sqlite3_finalize(s);
  sqlite3_close(c);
  return out;
}

void exec(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* c = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &c), SQLITE_OK);
  char* err = nullptr;
  ASSERT_EQ(sqlite3_exec(c, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_close(c);
}

class Map : public ::testing::Test {
 protected:
  Map() : site_(cbostm::load_site(dir_.write("site.yaml", kSite))) {}

  // One frame with one observation of ext_1, and the alerts it brings, in one transaction.
  std::int64_t frame(SemanticMap& map, double stamp, const std::string& label, std::vector<AlertEvent> events = {}) {
    std::int64_t obs_id = 0;
    map.transaction([&] {
      cbostm::MapFrame f;
      f.path = "/frames/" + std::to_string(static_cast<long>(stamp)) + ".pcd";
      f.stamp = stamp;
      f.robot = "r1";
      const auto fid = map.add_frame(f);
      cbostm::MapObservation o;
      o.frame_id = fid;
      o.stamp = stamp;
      o.robot = "r1";
      o.object_id = "ext_1";
      o.label = label;
      o.state = label;
      o.score = 0.9;
      o.runner_up = label == "present" ? "missing" : "present";
      o.runner_up_score = 0.6;
      o.points = 1234;
      o.truth = "present";
      cbostm::PoseEstimate p;
      p.W_T_O = cbostm::pose_from_xyz_rpy_deg({1, 2, 0.8}, {0, 0, 45});
      p.fitness = 0.8;
      p.rmse = 0.01;
      o.pose = p;
      if (label == "obstructed") {
        o.seen_share = 0.2;
        o.hidden_share = 0.8;
        o.blocker_depth = 1.4;
      }
      obs_id = map.add_observation(o);
      for (auto& e : events) {
        e.evidence = {obs_id};
        (void)map.apply(e);
      }
    });
    return obs_id;
  }

  AlertEvent event(AlertEvent::Type type, double stamp) {
    AlertEvent e;
    e.type = type;
    e.object_id = "ext_1";
    e.kind = AnomalyKind::missing;
    e.stamp = stamp;
    e.robot = "r1";
    e.state = "missing";
    e.detail = "state missing";
    return e;
  }

  cbostm::test::TempDir dir_;
  cbostm::Site site_;
};

TEST_F(Map, NewMapHasTheSchemaVersionAndWal) {
  const auto db = dir_ / "map.db";
  {
    SemanticMap map(db);
    EXPECT_EQ(map.schema_version(), SemanticMap::kSchemaVersion);
    map.transaction([&] { map.sync_objects(site_); });
  }
  EXPECT_EQ(query(db, "PRAGMA user_version"), std::to_string(SemanticMap::kSchemaVersion));
  EXPECT_EQ(query(db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(query(db, "SELECT count(*) FROM objects"), "2");
  EXPECT_EQ(query(db, "SELECT expected_state FROM objects WHERE id = 'door_1'"), "closed during 20:00-07:00");
}

TEST_F(Map, ObservationsAlertsAndTheirEvidenceRoundTrip) {
  SemanticMap map(dir_ / "map.db");
  map.transaction([&] { map.sync_objects(site_); });
  (void)frame(map, 1000, "present");
  const auto o2 = frame(map, 2000, "missing", {event(AlertEvent::Type::raised, 2000)});
  const auto o3 = frame(map, 3000, "present", {event(AlertEvent::Type::cleared, 3000)});
  EXPECT_TRUE(map.has_frame("/frames/2000.pcd", 2000));
  EXPECT_FALSE(map.has_frame("/frames/2000.pcd", 2001));

  const auto objects = map.objects();
  ASSERT_EQ(objects.size(), 2u);
  ASSERT_TRUE(objects[0].last);
  EXPECT_EQ(objects[0].last->state, "present");
  EXPECT_EQ(objects[0].last->stamp, 3000);
  ASSERT_TRUE(objects[0].last->pose);
  EXPECT_NEAR(objects[0].last->pose->W_T_O.translation().y(), 2.0, 1e-9);
  EXPECT_NEAR(cbostm::rpy_deg_from_rotation(objects[0].last->pose->W_T_O.linear()).z(), 45.0, 1e-9);
  EXPECT_FALSE(objects[1].last);

  const auto alerts = map.alerts();
  ASSERT_EQ(alerts.size(), 1u);
  EXPECT_EQ(alerts[0].kind, "missing");
  EXPECT_EQ(alerts[0].raised, 2000);
  ASSERT_TRUE(alerts[0].cleared);
  EXPECT_EQ(*alerts[0].cleared, 3000);
  EXPECT_EQ(alerts[0].raised_by, (std::vector<std::int64_t>{o2}));
  EXPECT_EQ(alerts[0].cleared_by, (std::vector<std::int64_t>{o3}));
  EXPECT_TRUE(map.alerts(true).empty());

  const auto h = map.history("ext_1");
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].stamp, 1000);
  EXPECT_EQ(h[2].stamp, 3000);
  EXPECT_EQ(map.history("ext_1", 2).front().stamp, 2000);
  EXPECT_EQ(map.counts().observations, 3u);
}

TEST_F(Map, WhatTheFrameSawOfTheAreaIsKept) {
  SemanticMap map(dir_ / "map.db");
  map.transaction([&] { map.sync_objects(site_); });
  (void)frame(map, 1000, "present");
  (void)frame(map, 2000, "obstructed");
  const auto h = map.history("ext_1", 10);
  ASSERT_EQ(h.size(), 2U);
  const auto& obstructed = h[0].label == "obstructed" ? h[0] : h[1];
  const auto& present = h[0].label == "obstructed" ? h[1] : h[0];
  ASSERT_TRUE(obstructed.hidden_share && obstructed.seen_share && obstructed.blocker_depth);
  EXPECT_DOUBLE_EQ(*obstructed.hidden_share, 0.8);
  EXPECT_DOUBLE_EQ(*obstructed.seen_share, 0.2);
  EXPECT_DOUBLE_EQ(*obstructed.blocker_depth, 1.4);
  EXPECT_FALSE(present.hidden_share || present.seen_share || present.blocker_depth);  // NULL: could not tell
  const std::string json = cbostm::map_observation_json(obstructed);  // what `map history --json` prints
  EXPECT_NE(json.find("\"hidden_share\":0.8"), std::string::npos) << json;
  EXPECT_NE(json.find("\"blocker_depth\":1.4"), std::string::npos) << json;
  EXPECT_NE(cbostm::map_observation_json(present).find("\"hidden_share\":null"), std::string::npos);
}

TEST_F(Map, AFailedFrameLeavesNothingBehind) {
  SemanticMap map(dir_ / "map.db");
  map.transaction([&] { map.sync_objects(site_); });
  (void)frame(map, 1000, "present");
  // Clearing an alert that is not open fails inside the frame's transaction: the whole frame goes.
  EXPECT_THROW((void)frame(map, 2000, "present", {event(AlertEvent::Type::cleared, 2000)}), cbostm::Error);
  EXPECT_FALSE(map.has_frame("/frames/2000.pcd", 2000));
  EXPECT_EQ(map.counts().frames, 1u);
  EXPECT_EQ(map.counts().observations, 1u);
}

TEST_F(Map, TracksAndReferencePoseAreKept) {
  const auto db = dir_ / "map.db";
  cbostm::ObjectTrack t;
  t.of(AnomalyKind::missing).open = true;
  t.of(AnomalyKind::missing).streak = 1;
  t.of(AnomalyKind::missing).evidence = {7};
  t.of(AnomalyKind::missing).detail = "state present (label present)";
  t.reference = cbostm::pose_from_xyz_rpy_deg({1, 2, 3}, {10, 20, 30});
  {
    SemanticMap map(db);
    map.transaction([&] {
      map.sync_objects(site_);
      map.save_track("ext_1", t);
    });
  }
  const SemanticMap map(db);
  const auto tracks = map.load_tracks();
  ASSERT_EQ(tracks.count("ext_1"), 1u);
  const auto& back = tracks.at("ext_1");
  EXPECT_TRUE(back.of(AnomalyKind::missing).open);
  EXPECT_EQ(back.of(AnomalyKind::missing).streak, 1);
  EXPECT_EQ(back.of(AnomalyKind::missing).evidence, (std::vector<std::int64_t>{7}));
  EXPECT_FALSE(back.of(AnomalyKind::moved).open);
  ASSERT_TRUE(back.reference);
  EXPECT_TRUE(back.reference->isApprox(*t.reference, 1e-12));
}

// Version 1 as it was released, frozen here: a migration test must start from the old schema, not
// from whatever the code creates today.
const char* kSchemaV1 = R"sql(
CREATE TABLE objects (id TEXT PRIMARY KEY, model TEXT NOT NULL, area TEXT NOT NULL, expected_state TEXT NOT NULL DEFAULT '');
CREATE TABLE frames (id INTEGER PRIMARY KEY, path TEXT NOT NULL, stamp REAL NOT NULL, robot TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL CHECK (status IN ('ok', 'skipped')), reason TEXT NOT NULL DEFAULT '', UNIQUE (path, stamp));
CREATE TABLE observations (id INTEGER PRIMARY KEY, frame_id INTEGER NOT NULL REFERENCES frames(id),
  object_id TEXT NOT NULL REFERENCES objects(id), stamp REAL NOT NULL, robot TEXT NOT NULL DEFAULT '',
  label TEXT NOT NULL, state TEXT NOT NULL, score REAL NOT NULL, runner_up TEXT NOT NULL DEFAULT '',
  runner_up_score REAL NOT NULL DEFAULT 0, rejected INTEGER NOT NULL DEFAULT 0, points INTEGER NOT NULL DEFAULT 0,
  x REAL, y REAL, z REAL, roll REAL, pitch REAL, yaw REAL, fitness REAL, rmse REAL, angle_deg REAL);
CREATE INDEX observations_by_object ON observations(object_id, stamp);
CREATE TABLE alerts (id INTEGER PRIMARY KEY, object_id TEXT NOT NULL REFERENCES objects(id), kind TEXT NOT NULL,
  raised REAL NOT NULL, raised_robot TEXT NOT NULL DEFAULT '', detail TEXT NOT NULL DEFAULT '', cleared REAL,
  cleared_robot TEXT NOT NULL DEFAULT '', cleared_detail TEXT NOT NULL DEFAULT '');
CREATE INDEX alerts_by_object ON alerts(object_id, kind, cleared);
CREATE TABLE alert_observations (alert_id INTEGER NOT NULL REFERENCES alerts(id),
  observation_id INTEGER NOT NULL REFERENCES observations(id), role TEXT NOT NULL CHECK (role IN ('raised', 'cleared')),
  PRIMARY KEY (alert_id, observation_id, role));
CREATE TABLE tracks (object_id TEXT NOT NULL REFERENCES objects(id), kind TEXT NOT NULL, open INTEGER NOT NULL,
  streak INTEGER NOT NULL, evidence TEXT NOT NULL DEFAULT '', detail TEXT NOT NULL DEFAULT '', PRIMARY KEY (object_id, kind));
INSERT INTO objects VALUES ('ext_1', 'extinguisher', 'center [0, 0, 0.8]', 'present');
INSERT INTO frames VALUES (1, '/old/f1.pcd', 500, 'r1', 'ok', '');
INSERT INTO observations (frame_id, object_id, stamp, robot, label, state, score) VALUES (1, 'ext_1', 500, 'r1', 'present', 'present', 0.95);
PRAGMA user_version = 1;
)sql";

TEST_F(Map, AVersion1MapIsMigratedAndKeepsItsData) {
  const auto db = dir_ / "old.db";
  exec(db, kSchemaV1);
  EXPECT_THROW(SemanticMap(db, SemanticMap::Access::read_only), cbostm::Error) << "a reader does not migrate";
  {
    SemanticMap map(db);
    EXPECT_EQ(map.schema_version(), SemanticMap::kSchemaVersion);
    const auto h = map.history("ext_1");
    ASSERT_EQ(h.size(), 1u);
    EXPECT_EQ(h[0].label, "present");
    EXPECT_EQ(h[0].truth, "");
    EXPECT_TRUE(map.has_frame("/old/f1.pcd", 500));
  }
  const SemanticMap reader(db, SemanticMap::Access::read_only);
  EXPECT_EQ(reader.counts().observations, 1u);
}

TEST_F(Map, RefusesANewerSchemaAndForeignDatabases) {
  const auto newer = dir_ / "newer.db";
  exec(newer, "CREATE TABLE x (a); PRAGMA user_version = 99;");
  try {
    SemanticMap map(newer);
    FAIL() << "opened a map of schema 99";
  } catch (const cbostm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newer.db"), std::string::npos) << e.what();
  }
  const auto foreign = dir_ / "foreign.db";
  exec(foreign, "CREATE TABLE songs (title TEXT);");
  EXPECT_THROW(SemanticMap{foreign}, cbostm::Error);
  std::ofstream(dir_ / "text.db") << "this is not a database at all, just some text in a file\n";
  EXPECT_THROW(SemanticMap{dir_ / "text.db"}, cbostm::Error);
  EXPECT_THROW(SemanticMap(dir_ / "absent.db", SemanticMap::Access::read_only), cbostm::Error);
}

TEST_F(Map, ExportsParseAndCarryTheCurrentState) {
  SemanticMap map(dir_ / "map.db");
  map.transaction([&] { map.sync_objects(site_); });
  (void)frame(map, 1000, "missing");
  (void)frame(map, 2000, "missing", {event(AlertEvent::Type::raised, 2000)});

  const std::string json = cbostm::map_export(map, cbostm::MapExportFormat::json);
  for (const char* key : {"\"schema_version\":5", "\"objects\":[", "\"open_alerts\":[{", "\"kind\":\"missing\"",
                          "\"last_seen_by\":\"r1\"", "\"state\":\"missing\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;

  const auto yaml_path = dir_ / "out" / "map.yaml";
  std::filesystem::create_directories(yaml_path.parent_path());
  cbostm::write_map_export(map, cbostm::MapExportFormat::yaml, yaml_path);
  const YAML::Node y = YAML::LoadFile(yaml_path.string());
  EXPECT_EQ(y["schema_version"].as<int>(), SemanticMap::kSchemaVersion);
  ASSERT_EQ(y["objects"].size(), 2u);
  EXPECT_EQ(y["objects"][0]["id"].as<std::string>(), "ext_1");
  EXPECT_EQ(y["objects"][0]["state"].as<std::string>(), "missing");
  EXPECT_EQ(y["objects"][0]["open_alerts"][0]["kind"].as<std::string>(), "missing");
  EXPECT_NEAR(y["objects"][0]["pose"]["xyz"][1].as<double>(), 2.0, 1e-9);
  EXPECT_TRUE(y["objects"][1]["state"].IsNull());
  EXPECT_EQ(y["alerts"].size(), 1u);
  // Atomic: nothing but the file itself is left in the folder.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(yaml_path.parent_path()), {}), 1);

  const auto preds = cbostm::map_predictions(map);
  ASSERT_EQ(preds.size(), 2u);
  EXPECT_EQ(preds[0].truth, "present");
  EXPECT_EQ(preds[0].predicted, "missing");
  const std::string csv = cbostm::map_export(map, cbostm::MapExportFormat::csv);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "file,object,model,truth,predicted,score,robot");
  EXPECT_THROW((void)cbostm::map_export_format_from_string("xml"), cbostm::Error);
  EXPECT_EQ(cbostm::iso8601_utc(1767614400.25), "2026-01-05T12:00:00.250Z");
}

}  // namespace
