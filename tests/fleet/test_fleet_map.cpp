// The fleet in the map, without a broker: the robot's outbox filled with each frame, the central
// map's merge of it (row for row what the robot holds; only the next seq; bad input refused and
// counted, never merged), the site-wide alert view, and a version 4 map migrated to version 5.
#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>
#include <cbostm/map/fleet_message.hpp>
#include <cbostm/map/map_outbox.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/map/site_alerts.hpp>

#include "fleet_rows.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

namespace {

using cbostm::AlertEvent;
using cbostm::AnomalyKind;
using cbostm::FleetMerge;
using cbostm::SemanticMap;
using cbostm::test::map_rows;

const char* kSite = R"(robots:
  r1: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }
  r2: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }
objects:
  - id: ext_1
    model: extinguisher
    area: { center: [0, 0, 0.8], size: [0.6, 0.6, 1.2] }
    grid: [7, 5, 10]
    labels: [present, missing]
    expect: { state: present }
)";

class FleetMap : public ::testing::Test {
 protected:
  cbostm::test::TempDir dir_;
  cbostm::Site site_ = cbostm::load_site(dir_.write("site.yaml", kSite));

  // One frame of robot `robot` committed as the patrol commits it, with its outbox message.
  static std::int64_t frame(SemanticMap& map, const std::string& robot, double stamp, const std::string& label,
                            std::vector<AlertEvent> events = {}, bool with_pose = false) {
    std::int64_t seq = 0;
    map.transaction([&] {
      cbostm::MapFrame f{0, "/data/" + robot + "/" + std::to_string(stamp) + ".pcd", stamp, robot, "ok", ""};
      const auto id = map.add_frame(f);
      cbostm::MapObservation o;
      o.frame_id = id;
      o.stamp = stamp;
      o.robot = robot;
      o.object_id = "ext_1";
      o.label = o.state = label;
      o.score = 0.1 + 0.2 + stamp * 1e-9;  // a real that prints with 17 digits
      o.runner_up = "missing";
      o.runner_up_score = 1.0 / 3.0;
      o.points = 1234;
      o.seen_share = 0.75;
      if (with_pose) {
        cbostm::PoseEstimate p;
        p.W_T_O = cbostm::pose_from_xyz_rpy_deg({1.0 / 7, 2.5, 0.0}, {0, 0, 33.3});
        p.fitness = 0.9;
        p.rmse = 0.01;
        p.angle_deg = 12.5;
        o.pose = p;
      }
      const auto obs = map.add_observation(o);
      for (auto& e : events) {
        e.evidence = {obs};
        (void)map.apply(e);
      }
      seq = map.queue_frame_message(id, events);
    });
    return seq;
  }

  // A robot's map at `path` with its outbox on and `n` frames of r1, one a second from `stamp`.
  void robot_map(const std::filesystem::path& path, int n, double stamp) const {
    SemanticMap map(path);
    map.enable_outbox();
    map.transaction([&] { map.sync_objects(site_); });
    for (int i = 0; i < n; ++i) (void)frame(map, "r1", stamp + i, "present");
  }

  static AlertEvent event(AlertEvent::Type type, const std::string& robot, double stamp) {
    AlertEvent e;
    e.type = type;
    e.object_id = "ext_1";
    e.kind = AnomalyKind::missing;
    e.stamp = stamp;
    e.robot = robot;
    e.detail = type == AlertEvent::Type::raised ? "state missing, expected present" : "present again";
    return e;
  }

  // Sends every message of `robot_map`'s outbox to `central` as the publisher would.
  static std::vector<FleetMerge> deliver(const std::filesystem::path& robot_map, const std::string& robot,
                                         SemanticMap& central, const cbostm::Site* site) {
    cbostm::MapOutbox outbox(robot_map);
    std::vector<FleetMerge> out;
    const auto base = outbox.first();
    for (const auto& m : outbox.after(0, 1000))
      out.push_back(central.merge_fleet_message("cbostm/v1/site/" + robot + "/frames", robot,
                                                cbostm::fleet_payload(robot, outbox.map_id(), m.seq, base, m.body), site));
    return out;
  }
};

TEST_F(FleetMap, TheCentralMapHoldsTheRobotsRowsExactly) {
  const auto r1 = dir_ / "r1.db", r2 = dir_ / "r2.db", central_path = dir_ / "central.db";
  for (const auto& [path, robot] : {std::pair{r1, std::string("r1")}, std::pair{r2, std::string("r2")}}) {
    SemanticMap map(path);
    map.enable_outbox();
    map.transaction([&] { map.sync_objects(site_); });
    EXPECT_EQ(frame(map, robot, 1000, "present", {}, true), 1);
    EXPECT_EQ(frame(map, robot, 1010, "missing", {event(AlertEvent::Type::raised, robot, 1010)}), 2);
    EXPECT_EQ(frame(map, robot, 1020, "present", {event(AlertEvent::Type::cleared, robot, 1020)}, true), 3);
  }
  SemanticMap central(central_path);
  central.transaction([&] { central.sync_objects(site_); });
  for (const auto& r : deliver(r1, "r1", central, &site_)) EXPECT_EQ(r.status, FleetMerge::Status::merged) << r.reason;
  for (const auto& r : deliver(r2, "r2", central, &site_)) EXPECT_EQ(r.status, FleetMerge::Status::merged) << r.reason;
  // Frames of two robots at the same path and stamp would be one in a robot's map; here both.
  const auto want = cbostm::test::union_of({r1, r2});
  EXPECT_EQ(map_rows(central_path), want);
  EXPECT_EQ(want.frames.size(), 6u);
  EXPECT_EQ(want.alerts.size(), 2u);
  EXPECT_EQ(want.evidence.size(), 4u);
  // Again: every message is now a duplicate, acknowledged, and nothing is added.
  for (const auto& r : deliver(r1, "r1", central, &site_)) {
    EXPECT_EQ(r.status, FleetMerge::Status::duplicate);
    EXPECT_EQ(r.last_seq, 3);
  }
  EXPECT_EQ(map_rows(central_path), want);
  const auto robots = central.fleet_robots();
  ASSERT_EQ(robots.size(), 2u);
  EXPECT_EQ(robots[0].last_seq, 3);
}

TEST_F(FleetMap, OnlyTheNextSeqIsMergedAndAcknowledgedOutboxMessagesGo) {
  const auto r1 = dir_ / "r1.db";
  robot_map(r1, 4, 2000);
  cbostm::MapOutbox outbox(r1);
  const auto all = outbox.after(0, 10);
  ASSERT_EQ(all.size(), 4u);
  SemanticMap central(dir_ / "central.db");
  const auto send = [&](std::size_t i, std::int64_t base) {
    return central.merge_fleet_message("t/r1/frames", "r1", cbostm::fleet_payload("r1", outbox.map_id(), all[i].seq, base, all[i].body),
                                       nullptr);
  };
  EXPECT_EQ(send(1, 1).status, FleetMerge::Status::out_of_order) << "seq 2 before seq 1 of a map never heard of";
  EXPECT_EQ(send(0, 1).status, FleetMerge::Status::merged);
  EXPECT_EQ(send(2, 1).status, FleetMerge::Status::out_of_order);
  EXPECT_EQ(send(1, 1).status, FleetMerge::Status::merged);
  EXPECT_EQ(send(0, 1).status, FleetMerge::Status::duplicate);
  EXPECT_EQ(send(2, 1).last_seq, 3);
  outbox.acknowledge(3);
  EXPECT_EQ(outbox.size(), 1u);
  EXPECT_EQ(outbox.first(), 4);
  EXPECT_EQ(central.counts().frames, 3u);
}

TEST_F(FleetMap, ABatchIsOneCommitAndARefusedMessageUndoesOnlyItself) {
  const auto r1 = dir_ / "r1.db";
  robot_map(r1, 3, 4000);
  cbostm::MapOutbox outbox(r1);
  const auto all = outbox.after(0, 10);
  const auto in = [&](std::size_t i) {
    return cbostm::FleetIncoming{"t/r1/frames", "r1", cbostm::fleet_payload("r1", outbox.map_id(), all[i].seq, 1, all[i].body)};
  };
  SemanticMap central(dir_ / "central.db");
  central.transaction([&] { central.sync_objects(site_); });
  std::string unknown = in(1).payload;
  unknown.replace(unknown.find("\"o\":\"ext_1\""), 11, "\"o\":\"ext_9\"");
  const auto r = central.merge_fleet_messages(
      {in(0), {"t/r1/frames", "r1", unknown}, in(1), in(0), in(2), {"t/r1/frames", "r1", "junk"}}, &site_);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0].status, FleetMerge::Status::merged);
  EXPECT_EQ(r[1].status, FleetMerge::Status::rejected) << "seq 2 naming an object the site does not know";
  EXPECT_EQ(r[2].status, FleetMerge::Status::merged) << "the good seq 2 after it";
  EXPECT_EQ(r[3].status, FleetMerge::Status::duplicate);
  EXPECT_EQ(r[4].status, FleetMerge::Status::merged);
  EXPECT_EQ(r[4].last_seq, 3);
  EXPECT_EQ(r[5].status, FleetMerge::Status::rejected);
  EXPECT_EQ(map_rows(dir_ / "central.db").observations, map_rows(r1).observations);
  EXPECT_EQ(central.fleet_rejected(), 2u);
}

TEST_F(FleetMap, BadInputIsRefusedCountedAndNeverMerged) {
  SemanticMap central(dir_ / "central.db");
  central.transaction([&] { central.sync_objects(site_); });
  const auto r1 = dir_ / "r1.db";
  robot_map(r1, 1, 3000);
  const cbostm::MapOutbox outbox(r1);
  const std::string good = cbostm::fleet_payload("r1", outbox.map_id(), 1, 1, outbox.after(0, 1).at(0).body);
  std::string unknown_object = good;
  unknown_object.replace(unknown_object.find("\"o\":\"ext_1\""), 11, "\"o\":\"ext_9\"");
  std::string nan_score = good;
  const auto sc = nan_score.find("\"sc\":") + 5;
  nan_score.replace(sc, nan_score.find(',', sc) - sc, ".nan");
  std::string binary;
  for (int i = 0; i < 512; ++i) binary += static_cast<char>((i * 37) & 0xff);
  std::string v2 = good;
  v2.replace(0, 6, "{\"v\":2");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"not json", "{\"v\":1,\"robot\":"},
      {"foreign", "{\"temperature\": 21.5}"},
      {"foreign text", "hello"},
      {"wrong version", v2},
      {"unknown object", unknown_object},
      {"too large", std::string(cbostm::kMaxFleetPayload + 1, ' ')},
      {"no frame", "{\"v\":1,\"robot\":\"r1\",\"map\":\"x\",\"seq\":1,\"base\":1}"},
      {"seq not a number", "{\"v\":1,\"robot\":\"r1\",\"map\":\"x\",\"seq\":\"one\",\"base\":1,\"f\":{}}"},
      {"deep", std::string(5000, '[')},
      {"a score that is not finite", nan_score},
      {"binary", binary},
  };
  for (const auto& [what, payload] : bad) {
    const auto r = central.merge_fleet_message("cbostm/v1/site/r1/frames", "r1", payload, &site_);
    EXPECT_EQ(r.status, FleetMerge::Status::rejected) << what;
    EXPECT_FALSE(r.reason.empty()) << what;
    for (const char c : r.reason) EXPECT_TRUE(c >= 0x20 && c <= 0x7e) << what << ": the reason is one printable line";
  }
  // A robot the site does not know, and a robot on another robot's topic.
  std::string r7 = good;
  r7.replace(r7.find("\"robot\":\"r1\""), 12, "\"robot\":\"r7\"");
  EXPECT_EQ(central.merge_fleet_message("cbostm/v1/site/r7/frames", "r7", r7, &site_).status, FleetMerge::Status::rejected);
  EXPECT_EQ(central.merge_fleet_message("cbostm/v1/site/r2/frames", "r2", good, &site_).status,
            FleetMerge::Status::rejected);
  EXPECT_EQ(central.counts().frames, 0u);
  EXPECT_EQ(central.counts().observations, 0u);
  EXPECT_EQ(central.fleet_rejected(), bad.size() + 2);
  // The good one still merges afterwards.
  EXPECT_EQ(central.merge_fleet_message("cbostm/v1/site/r1/frames", "r1", good, &site_).status, FleetMerge::Status::merged);
}

TEST(SiteAlerts, OverlappingAlertsOfSeveralRobotsAreOne) {
  const auto alert = [](std::int64_t id, const std::string& robot, double raised, std::optional<double> cleared) {
    cbostm::MapAlert a;
    a.id = id;
    a.object_id = "ext_1";
    a.kind = "missing";
    a.raised = raised;
    a.raised_robot = robot;
    a.cleared = cleared;
    return a;
  };
  const auto site = cbostm::site_alerts(
      {alert(1, "r1", 100, 200), alert(2, "r2", 150, 260), alert(3, "r3", 250, 300), alert(4, "r1", 400, std::nullopt),
       alert(5, "r2", 420, 430)});
  ASSERT_EQ(site.size(), 2u);
  EXPECT_EQ(site[0].robots, (std::vector<std::string>{"r1", "r2", "r3"}));
  ASSERT_TRUE(site[0].cleared);
  EXPECT_EQ(*site[0].cleared, 300) << "when the last of them cleared";
  EXPECT_EQ(site[0].alerts.size(), 3u);
  EXPECT_EQ(site[1].raised, 400);
  EXPECT_FALSE(site[1].cleared) << "r1's is still open";
  EXPECT_EQ(site[1].robots, (std::vector<std::string>{"r1", "r2"}));
}

// Version 4 as it was released (version 1 of test_semantic_map.cpp, then 2, 3 and 4), frozen here.
const char* kSchemaV4 = R"sql(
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
ALTER TABLE observations ADD COLUMN truth TEXT NOT NULL DEFAULT '';
ALTER TABLE objects ADD COLUMN reference_pose TEXT NOT NULL DEFAULT '';
CREATE TABLE attempts (subject TEXT PRIMARY KEY, count INTEGER NOT NULL, pid INTEGER NOT NULL, host TEXT NOT NULL DEFAULT '',
  started REAL NOT NULL);
ALTER TABLE observations ADD COLUMN seen_share REAL;
ALTER TABLE observations ADD COLUMN hidden_share REAL;
ALTER TABLE observations ADD COLUMN blocker_depth REAL;
INSERT INTO objects (id, model, area) VALUES ('ext_1', 'extinguisher', 'center [0, 0, 0.8]');
INSERT INTO frames VALUES (1, '/old/f1.pcd', 500, 'r1', 'ok', '');
INSERT INTO frames VALUES (2, '/old/f2.pcd', 510, 'r1', 'ok', '');
INSERT INTO observations (frame_id, object_id, stamp, robot, label, state, score, seen_share)
  VALUES (1, 'ext_1', 500, 'r1', 'missing', 'missing', 0.95, 0.5), (2, 'ext_1', 510, 'r1', 'missing', 'missing', 0.9, NULL);
INSERT INTO alerts (id, object_id, kind, raised, raised_robot, detail) VALUES (1, 'ext_1', 'missing', 510, 'r1', 'gone');
INSERT INTO alert_observations VALUES (1, 1, 'raised'), (1, 2, 'raised');
PRAGMA user_version = 4;
)sql";

TEST_F(FleetMap, AVersion4MapMigratesWithItsRowsAndLinks) {
  const auto db = dir_ / "v4.db";
  sqlite3* c = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &c), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(c, kSchemaV4, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(c);
  const auto before = map_rows(db);
  {
    SemanticMap map(db);
    EXPECT_EQ(map.schema_version(), 5);
    EXPECT_TRUE(map.has_frame("/old/f1.pcd", 500));
    EXPECT_FALSE(map.outbox_enabled()) << "a map that never published does not grow an outbox";
    // Clearing the migrated alert still finds it (it is this map's own: source '').
    AlertEvent e;
    e.type = AlertEvent::Type::cleared;
    e.object_id = "ext_1";
    e.kind = AnomalyKind::missing;
    e.stamp = 520;
    map.transaction([&] { (void)map.apply(e); });
    EXPECT_EQ(map.counts().open_alerts, 0u);
  }
  auto after = map_rows(db);
  EXPECT_EQ(after.frames, before.frames);
  EXPECT_EQ(after.observations, before.observations);
  EXPECT_EQ(after.evidence.size(), before.evidence.size());
  EXPECT_EQ(cbostm::test::one(db, "PRAGMA foreign_key_check"), "");
}

}  // namespace
