// cboscan patrol end to end on a 14-hour patrol made in code: the alerts it must raise and clear,
// bad input on the way, the map commands, templates re-read during the run, and a SIGKILL in the
// middle of a run followed by a restart.
#include <cbostm/io/frame_io.hpp>
#include <cbostm/map/patrol_runner.hpp>
#include <cbostm/match/recorder.hpp>

#include "map_rows.hpp"
#include "patrol_scene.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

using cbostm::test::one;
using cbostm::test::rows;
using cbostm::test::run_command;
using cbostm::test::spawn;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class Patrol : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new TempDir;
    data_->write("site.yaml", cbostm::test::kPatrolSite);
    const cbostm::Site site = cbostm::load_site(*data_ / "site.yaml");
    cbostm::test::record_patrol_templates(site, *data_ / "templates", 4);
    cbostm::test::write_patrol_stream(*data_ / "stream", cbostm::test::patrol_timeline());
  }
  static void TearDownTestSuite() { delete data_; }

  static std::string patrol(const std::string& map, const std::string& extra = "") {
    return kCboscan + " patrol --site " + (*data_ / "site.yaml").string() + " --templates " +
           (*data_ / "templates").string() + " --map " + map + " --utc-offset +00:00 " + extra;
  }
  static TempDir* data_;
};
TempDir* Patrol::data_ = nullptr;

TEST_F(Patrol, EveryInjectedChangeIsAlertedOnceAndClearedOnce) {
  TempDir out;
  const std::string map = (out / "map.db").string();
  const auto r = run_command(patrol(map, (*data_ / "stream").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "168 frames processed, 0 skipped")) << r.err;
  const auto events = lines(r.out);
  ASSERT_EQ(events.size(), 6u) << r.out;
  // In time order: missing (from +2 h), obstructed (+6 h), the door open at night (+9 h).
  EXPECT_TRUE(has(events[0], R"("event":"raised","object":"ext_1","model":"extinguisher","kind":"missing")")) << events[0];
  EXPECT_TRUE(has(events[1], R"("event":"cleared","object":"ext_1")") && has(events[1], R"("kind":"missing")")) << events[1];
  EXPECT_TRUE(has(events[2], R"("event":"raised","object":"ext_1")") && has(events[2], R"("kind":"obstructed")")) << events[2];
  EXPECT_TRUE(has(events[3], R"("event":"cleared","object":"ext_1")") && has(events[3], R"("kind":"obstructed")")) << events[3];
  EXPECT_TRUE(has(events[4], R"("event":"raised","object":"door_1")") && has(events[4], R"("kind":"unexpected_state")"))
      << events[4];
  EXPECT_TRUE(has(events[4], R"("state":"open")")) << events[4];
  EXPECT_TRUE(has(events[5], R"("event":"cleared","object":"door_1")")) << events[5];
  // Raised at the second missing visit (+2h10), not at the noisy frame at +1 h.
  EXPECT_TRUE(has(events[0], R"("time":"2026-01-05T14:10:00.000Z")")) << events[0];
  EXPECT_TRUE(has(events[4], R"("time":"2026-01-05T21:15:00.000Z")")) << events[4];
  // Robots: from the sidecar where there is one, else from the file name.
  EXPECT_EQ(one(map, "SELECT count(DISTINCT robot) FROM observations"), "2");
  EXPECT_EQ(one(map, "SELECT count(*) FROM alert_observations"), "12");  // confirm 2 x (3 raised + 3 cleared)

  auto s = run_command(kCboscan + " map show --map " + map + " --json");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto objects = lines(s.out);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_TRUE(has(objects[0], R"("id":"ext_1")") && has(objects[0], R"("state":"present")")) << objects[0];
  EXPECT_TRUE(has(objects[0], R"("open_alerts":[])")) << objects[0];
  EXPECT_TRUE(has(objects[1], R"("last_seen_time":"2026-01-06T01:55:00.000Z")")) << objects[1];
  s = run_command(kCboscan + " map show --map " + map);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_TRUE(has(s.out, "168 frames (0 skipped), 168 observations, 3 alerts (0 open)")) << s.out;

  s = run_command(kCboscan + " map alerts --map " + map);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(lines(s.out).size(), 3u) << s.out;
  s = run_command(kCboscan + " map alerts --open --map " + map);
  EXPECT_TRUE(lines(s.out).empty()) << s.out;
  s = run_command(kCboscan + " map history door_1 --limit 5 --map " + map);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(lines(s.out).size(), 5u) << s.out;
  s = run_command(kCboscan + " map history nope --map " + map);
  EXPECT_EQ(s.exit_code, 1);
  EXPECT_TRUE(has(s.err, "no object 'nope'")) << s.err;

  // The observations with a truth label, scored by cboscan metrics.
  s = run_command(kCboscan + " map export --map " + map + " --format csv --out " + (out / "obs.csv").string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  s = run_command(kCboscan + " metrics " + (out / "obs.csv").string() + " --site " + (*data_ / "site.yaml").string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_TRUE(has(s.out, "extinguisher") && has(s.out, "door")) << s.out;
  s = run_command(kCboscan + " map export --map " + map + " --format yaml --out " + (out / "map.yaml").string());
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_TRUE(std::filesystem::file_size(out / "map.yaml") > 100);
}

TEST_F(Patrol, BadInputIsLoggedAndSkippedAndTheRunGoesOn) {
  TempDir in, store;
  std::filesystem::copy(*data_ / "templates", store.path(), std::filesystem::copy_options::recursive);
  store.write("ext_1/corrupt.yaml", "object: ext_1\nlabel: [oops\n");
  const double t0 = cbostm::test::kPatrolStart;
  const auto visits = cbostm::test::patrol_timeline(6);
  cbostm::test::write_patrol_stream(in.path(), visits);
  in.write("r1_" + std::to_string(static_cast<long>(t0) + 1) + ".pcd", "# .PCD v0.7\nFIELDS x y z\ngarbage\n");
  cbostm::Frame nowhere;  // a frame whose points fall in no area
  nowhere.points.assign(500, Eigen::Vector3f(40.0f, 40.0f, 40.0f));
  nowhere.width = 500;
  cbostm::write_pcd(in / ("r1_" + std::to_string(static_cast<long>(t0) + 2) + ".pcd"), nowhere);
  in.write("r2_" + std::to_string(static_cast<long>(t0) + 3) + ".pcd", "x");
  in.write("r2_" + std::to_string(static_cast<long>(t0) + 3) + ".truth.yaml", "stamp: [1, 2\n");

  TempDir out;
  const std::string map = (out / "map.db").string();
  const std::string cmd = kCboscan + " patrol --site " + (*data_ / "site.yaml").string() + " --templates " +
                          store.path().string() + " --map " + map + " --utc-offset +00:00 " + in.path().string();
  auto r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "template refused:") && has(r.err, "corrupt.yaml")) << r.err;
  EXPECT_TRUE(has(r.err, "6 frames processed, 3 skipped")) << r.err;
  EXPECT_TRUE(has(r.err, "no object in view")) << r.err;
  EXPECT_EQ(rows(map, "SELECT reason FROM frames WHERE status = 'skipped'").size(), 3u);
  // Run again: nothing is done twice, and the skipped frames are not retried either.
  r = run_command(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "0 frames processed, 0 skipped, 9 already in the map")) << r.err;
  EXPECT_EQ(one(map, "SELECT count(*) FROM observations"), "6");
}

TEST_F(Patrol, TemplatesAreReReadWhileTheRunGoesOn) {
  TempDir store, out;
  const cbostm::Site site = cbostm::load_site(*data_ / "site.yaml");
  cbostm::TemplateStore templates(store.path(), cbostm::TemplateStore::OnBadFile::skip);
  cbostm::SemanticMap map(out / "map.db");
  cbostm::PatrolRunner runner(site, templates, map, {"", cbostm::LocalClock{0}});
  const auto visits = cbostm::test::patrol_timeline(4);
  TempDir in;
  cbostm::test::write_patrol_stream(in.path(), visits);
  const auto list = cbostm::list_patrol_frames({in.path()});
  ASSERT_EQ(list.frames.size(), 4u);

  EXPECT_FALSE(runner.refresh_templates());
  auto o = runner.process(list.frames[0]);
  EXPECT_EQ(o.status, cbostm::PatrolOutcome::Status::skipped);
  EXPECT_TRUE(has(o.reason, "no templates")) << o.reason;
  // Someone records templates while the patrol runs; the next frame sees them.
  cbostm::test::record_patrol_templates(site, store.path(), 2);
  EXPECT_TRUE(runner.refresh_templates());
  o = runner.process(list.frames[1]);
  EXPECT_EQ(o.status, cbostm::PatrolOutcome::Status::processed) << o.reason;
  EXPECT_EQ(o.observations, 1u);
  EXPECT_EQ(o.robot, "r1");
  EXPECT_EQ(runner.process(list.frames[1]).status, cbostm::PatrolOutcome::Status::already_in_map);
}

// A frame that is not a file (a ROS message) goes through the same bookkeeping: the answers of the
// file, once per key and stamp, skipped with its reason when nothing is in view.
TEST_F(Patrol, FramesFromMemoryAreRecordedLikeFiles) {
  const cbostm::Site site = cbostm::load_site(*data_ / "site.yaml");
  cbostm::TemplateStore templates(*data_ / "templates");
  TempDir out;
  cbostm::SemanticMap by_file(out / "file.db"), by_stream(out / "stream.db");
  cbostm::PatrolRunner from_file(site, templates, by_file, {"", cbostm::LocalClock{0}});
  cbostm::PatrolRunner from_stream(site, templates, by_stream, {"", cbostm::LocalClock{0}});
  TempDir in;
  cbostm::test::write_patrol_stream(in.path(), cbostm::test::patrol_timeline(4));
  const auto list = cbostm::list_patrol_frames({in.path()});
  ASSERT_EQ(list.frames.size(), 4u);
  for (const auto& info : list.frames) {
    const auto a = from_file.process(info);
    ASSERT_EQ(a.status, cbostm::PatrolOutcome::Status::processed) << a.reason;
    const cbostm::Frame frame = cbostm::read_frame(info.path);
    const Eigen::Isometry3d W_T_S = info.base_pose ? site.sensor_pose(a.robot, *info.base_pose) : frame.W_T_S;
    const cbostm::StreamFrameInfo msg{"/camera/depth/points@" + std::to_string(info.stamp), info.stamp, a.robot, {}, {}};
    const auto b = from_stream.process(frame, W_T_S, msg);
    ASSERT_EQ(b.status, cbostm::PatrolOutcome::Status::processed) << b.reason;
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (std::size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_EQ(a.objects[i].label, b.objects[i].label);
      EXPECT_DOUBLE_EQ(a.objects[i].match.score, b.objects[i].match.score);
    }
    EXPECT_EQ(a.events.size(), b.events.size());
    EXPECT_EQ(from_stream.process(frame, W_T_S, msg).status,
              cbostm::PatrolOutcome::Status::already_in_map);
  }
  EXPECT_EQ(one(out / "file.db", "SELECT group_concat(label) FROM observations ORDER BY id"),
            one(out / "stream.db", "SELECT group_concat(label) FROM observations ORDER BY id"));
  // Looking away from every object: skipped, with the reason, under the message's key.
  const cbostm::Frame frame = cbostm::read_frame(list.frames[0].path);
  const cbostm::StreamFrameInfo away{"/camera/depth/points@1", 1.0, "r1", {}, {}};
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 500);
  const auto s = from_stream.process(frame, up, away);
  EXPECT_EQ(s.status, cbostm::PatrolOutcome::Status::skipped);
  EXPECT_EQ(one(out / "stream.db", "SELECT reason FROM frames WHERE path = '/camera/depth/points@1'"), s.reason);
  // ... and as the frame of the robot that sent it, as a processed frame would be.
  EXPECT_EQ(one(out / "stream.db", "SELECT robot FROM frames WHERE path = '/camera/depth/points@1'"), "r1");
  EXPECT_EQ(s.robot, "r1");
}

TEST_F(Patrol, OnAlertRunsACommandWithTheAlertOnStdin) {
  TempDir out;
  const auto hook = out / "alerts.jsonl";
  const auto r = run_command(patrol((out / "map.db").string(),
                                    "--quiet --on-alert 'cat >> " + hook.string() + "' " + (*data_ / "stream").string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(hook);
  std::stringstream got;
  got << in.rdbuf();
  EXPECT_EQ(got.str(), r.out);
}

TEST_F(Patrol, WatchFollowsADirectoryAsFramesArrive) {
  TempDir in, out;
  const auto visits = cbostm::test::patrol_timeline(40);
  TempDir staging;
  cbostm::test::write_patrol_stream(staging.path(), visits);
  std::vector<std::filesystem::path> frames;
  for (const auto& e : std::filesystem::directory_iterator(staging.path())) frames.push_back(e.path());
  std::sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) {
    return a.extension() == ".yaml" && b.extension() != ".yaml";  // sidecars before their frames
  });
  const std::string map = (out / "map.db").string();
  std::thread robot([&] {
    for (const auto& f : frames) {
      std::filesystem::rename(f, in / f.filename().string());
      if (f.extension() == ".pcd") std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const auto r = run_command(patrol(map, "--watch " + in.path().string() + " --poll 0.05 --idle-exit 1.5"));
  robot.join();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(one(map, "SELECT count(*) FROM frames"), "40") << r.err;
}

// Starts `command` with /bin/sh -c "exec ..." so the pid is cboscan's own.
TEST_F(Patrol, SigkillMidRunThenRestartLosesNothingAndCountsNothingTwice) {
  TempDir out;
  const auto killed_map = out / "killed.db";
  const std::string stream = (*data_ / "stream").string();
  const pid_t pid = spawn(patrol(killed_map.string(), stream + " > " + (out / "run1.out").string() + " 2> " +
                                                          (out / "run1.err").string()));
  ASSERT_GT(pid, 0);
  // Kill it once a few dozen frames are committed.
  int status = 0;
  bool exited = false;
  for (int i = 0; i < 20000; ++i) {
    const std::string n = one(killed_map, "SELECT count(*) FROM frames");
    if (!n.empty() && std::stoi(n) >= 40) break;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << "the patrol finished before it could be killed";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  EXPECT_EQ(one(killed_map, "PRAGMA integrity_check"), "ok");
  const auto before = rows(killed_map, "SELECT o.id, f.path, f.stamp, o.object_id, o.label, o.score FROM observations o "
                                       "JOIN frames f ON f.id = o.frame_id ORDER BY o.id");
  const int committed = std::stoi(one(killed_map, "SELECT count(*) FROM frames"));
  EXPECT_GE(committed, 40);
  EXPECT_LT(committed, 168) << "killed mid-run";
  EXPECT_EQ(before.size(), static_cast<std::size_t>(committed)) << "each committed frame has its observation";

  const auto r = run_command(patrol(killed_map.string(), stream));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, std::to_string(168 - committed) + " frames processed, 0 skipped, " +
                             std::to_string(committed) + " already in the map"))
      << r.err;
  EXPECT_EQ(one(killed_map, "PRAGMA integrity_check"), "ok");
  EXPECT_EQ(one(killed_map, "SELECT count(*) FROM frames"), "168");
  EXPECT_EQ(one(killed_map, "SELECT count(*) FROM (SELECT DISTINCT path, stamp FROM frames)"), "168");
  EXPECT_EQ(one(killed_map, "SELECT count(*) FROM observations"), "168");
  EXPECT_EQ(one(killed_map, "SELECT max(n) FROM (SELECT count(*) AS n FROM observations GROUP BY frame_id)"), "1");
  // Every observation committed before the kill is still there, unchanged.
  const auto after = rows(killed_map, "SELECT o.id, f.path, f.stamp, o.object_id, o.label, o.score FROM observations o "
                                      "JOIN frames f ON f.id = o.frame_id ORDER BY o.id");
  ASSERT_GE(after.size(), before.size());
  EXPECT_TRUE(std::equal(before.begin(), before.end(), after.begin()));

  // And the alerts are those of a run that was never interrupted.
  const auto clean_map = out / "clean.db";
  ASSERT_EQ(run_command(patrol(clean_map.string(), stream)).exit_code, 0);
  const std::string alerts_sql = "SELECT object_id, kind, raised, raised_robot, cleared, cleared_robot FROM alerts ORDER BY id";
  const auto clean = rows(clean_map, alerts_sql);
  EXPECT_EQ(clean.size(), 3u);
  EXPECT_EQ(rows(killed_map, alerts_sql), clean);
  const std::string tracks_sql = "SELECT object_id, kind, open, streak FROM tracks ORDER BY object_id, kind";
  EXPECT_EQ(rows(killed_map, tracks_sql), rows(clean_map, tracks_sql));
}

}  // namespace
