#include <cbostm/map/semantic_map.hpp>

#include "map/map_db.hpp"
#include "map/map_schema.hpp"
#include "map/sqlite_util.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>

#include <fmt/core.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cctype>
#include <ctime>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace cbostm {

using map_detail::exec;
using map_detail::Statement;

namespace {

std::string ids_text(const std::vector<std::int64_t>& ids) { return fmt::format("{}", fmt::join(ids, ",")); }

std::vector<std::int64_t> ids_from(const std::string& text) {
  std::vector<std::int64_t> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(std::stoll(item));
  return out;
}

std::string pose_text(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d& t = T.translation();
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}", t.x(), t.y(), t.z(), q.w(), q.x(),
                     q.y(), q.z());
}

std::optional<Eigen::Isometry3d> pose_from(const std::string& text) {
  std::istringstream in(text);
  double v[7];
  for (double& x : v)
    if (!(in >> x)) return std::nullopt;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

std::string vec_text(const Eigen::Vector3d& v) { return fmt::format("[{:g}, {:g}, {:g}]", v.x(), v.y(), v.z()); }

std::string expected_text(const ObjectSpec& o) {
  if (!o.expect || o.expect->states.empty()) return "";
  std::string s = fmt::format("{}", fmt::join(o.expect->states, " or "));
  std::vector<std::string> windows;
  for (const auto& w : o.expect->during)
    windows.push_back(fmt::format("{:02d}:{:02d}-{:02d}:{:02d}", w.start_minute / 60, w.start_minute % 60,
                                  w.end_minute / 60, w.end_minute % 60));
  if (!windows.empty()) s += fmt::format(" during {}", fmt::join(windows, ", "));
  return s;
}

constexpr const char* kObservationColumns =
    "o.id, o.frame_id, f.path, o.stamp, o.robot, o.object_id, m.model, o.label, o.state, o.score, o.runner_up, "
    "o.runner_up_score, o.rejected, o.points, o.truth, o.x, o.y, o.z, o.roll, o.pitch, o.yaw, o.fitness, o.rmse, "
    "o.angle_deg, o.seen_share, o.hidden_share, o.blocker_depth FROM observations o JOIN frames f ON f.id = o.frame_id JOIN objects m ON m.id = o.object_id ";

MapObservation observation_from(const Statement& s) {
  MapObservation o;
  o.id = s.int64(0);
  o.frame_id = s.int64(1);
  o.frame = s.text(2);
  o.stamp = s.real(3);
  o.robot = s.text(4);
  o.object_id = s.text(5);
  o.model = s.text(6);
  o.label = s.text(7);
  o.state = s.text(8);
  o.score = s.real(9);
  o.runner_up = s.text(10);
  o.runner_up_score = s.real(11);
  o.rejected = s.int64(12) != 0;
  o.points = static_cast<std::size_t>(s.int64(13));
  o.truth = s.text(14);
  if (!s.is_null(15)) {
    PoseEstimate p;
    p.W_T_O = pose_from_xyz_rpy_deg({s.real(15), s.real(16), s.real(17)}, {s.real(18), s.real(19), s.real(20)});
    p.fitness = s.opt_real(21).value_or(0.0);
    p.rmse = s.opt_real(22).value_or(0.0);
    p.angle_deg = s.opt_real(23);
    o.pose = p;
  }
  o.seen_share = s.opt_real(24);
  o.hidden_share = s.opt_real(25);
  o.blocker_depth = s.opt_real(26);
  return o;
}

constexpr const char* kAlertColumns =
    "id, object_id, kind, raised, raised_robot, detail, cleared, cleared_robot, cleared_detail FROM alerts ";

MapAlert alert_from(const Statement& s) {
  MapAlert a;
  a.id = s.int64(0);
  a.object_id = s.text(1);
  a.kind = s.text(2);
  a.raised = s.real(3);
  a.raised_robot = s.text(4);
  a.detail = s.text(5);
  a.cleared = s.opt_real(6);
  a.cleared_robot = s.text(7);
  a.cleared_detail = s.text(8);
  return a;
}

}  // namespace

namespace {

bool directory_writable(const std::filesystem::path& file) {
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  return ::access(dir.c_str(), W_OK) == 0;
}

// An SQLite "file:" URI of `file`, percent-encoding every byte a URI could read otherwise.
std::string file_uri(const std::filesystem::path& file) {
  std::string out = "file:";
  for (const unsigned char c : std::filesystem::absolute(file).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') out += static_cast<char>(c);
    else out += fmt::format("%{:02X}", c);
  }
  return out;
}

std::int64_t table_count(sqlite3* db, const std::filesystem::path& file) {
  Statement s(db, file, "SELECT count(*) FROM sqlite_master");
  return s.step() ? s.int64(0) : 0;
}

// A damaged page is found before anything is written on top of it.
void check_not_damaged(sqlite3* db, const std::filesystem::path& file) {
  std::string verdict;
  try {
    Statement s(db, file, "PRAGMA quick_check(1)");
    if (s.step()) verdict = s.text(0);
  } catch (const Error& e) {
    verdict = e.what();
  }
  if (verdict != "ok")
    throw Error(fmt::format("{}: the map is damaged (PRAGMA quick_check: {}); keep it for inspection and start a "
                            "new map or restore a backup",
                            file.string(), verdict.substr(0, 200)));
}

}  // namespace

SemanticMap::SemanticMap(const std::filesystem::path& path, Access access) : path_(path), db_(std::make_unique<Db>()) {
  const bool rw = access == Access::read_write;
  if (!rw && !std::filesystem::exists(path)) throw Error(fmt::format("{}: no such map", path.string()));
  if (rw) db_->lock.emplace(path);
  // Read-only media: SQLite cannot create MAP-shm there, but a map closed cleanly (its WAL
  // checkpointed and gone) is whole in MAP itself and can be read as immutable.
  std::filesystem::path wal = path;
  wal += "-wal";
  const bool immutable = !rw && !directory_writable(path) && !std::filesystem::exists(wal);
  const int flags = rw ? (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE)
                       : SQLITE_OPEN_READONLY | (immutable ? SQLITE_OPEN_URI : 0);
  const std::string name = immutable ? file_uri(path) + "?immutable=1" : path.string();
  if (sqlite3_open_v2(name.c_str(), &db_->conn, flags, nullptr) != SQLITE_OK)
    map_detail::fail(db_->conn, path, "cannot open the map");
  // A reader (cboscan map) and the patrol writing may meet; wait for each other rather than fail.
  sqlite3_busy_timeout(db_->conn, 10000);
  if (rw) {
    // WAL: readers never block the patrol; FULL: a committed frame survives power loss too.
    exec(db_->conn, path, "PRAGMA journal_mode = WAL");
    exec(db_->conn, path, "PRAGMA synchronous = FULL");
    exec(db_->conn, path, "PRAGMA foreign_keys = ON");
    check_not_damaged(db_->conn, path);
    map_detail::migrate(db_->conn, path);
  } else {
    int v = map_detail::user_version(db_->conn, path);
    // A patrol creating the map commits its whole schema at once; until then the file is empty.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (v == 0 && table_count(db_->conn, path) == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      v = map_detail::user_version(db_->conn, path);
    }
    if (v == 0)
      throw Error(table_count(db_->conn, path) == 0
                      ? fmt::format("{}: not a semantic map: an empty database, still empty after 5 s (a patrol "
                                    "creating a map fills it at once)",
                                    path.string())
                      : fmt::format("{}: not a semantic map (no schema version)", path.string()));
    if (v > map_detail::latest_schema_version())
      throw Error(fmt::format("{}: map schema version {} is newer than this cbostm knows ({})", path.string(), v,
                              map_detail::latest_schema_version()));
    if (v < map_detail::latest_schema_version())
      throw Error(fmt::format("{}: map schema version {} is older than {}; opening it for writing (a patrol) migrates it",
                              path.string(), v, map_detail::latest_schema_version()));
  }
}

SemanticMap::~SemanticMap() = default;

int SemanticMap::schema_version() const { return map_detail::user_version(db_->conn, path_); }

void SemanticMap::transaction(const std::function<void()>& body) {
  exec(db_->conn, path_, "BEGIN IMMEDIATE");
  try {
    body();
    exec(db_->conn, path_, "COMMIT");
  } catch (...) {
    sqlite3_exec(db_->conn, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void SemanticMap::sync_objects(const Site& site) {
  Statement s(db_->conn, path_,
              "INSERT INTO objects (id, model, area, expected_state) VALUES (?1, ?2, ?3, ?4) "
              "ON CONFLICT (id) DO UPDATE SET model = ?2, area = ?3, expected_state = ?4");
  for (const auto& o : site.objects) {
    s.bind(1, o.id).bind(2, o.model);
    s.bind(3, fmt::format("center {} size {} rpy {}", vec_text(o.area.center), vec_text(o.area.size),
                          vec_text(o.area.rpy_deg)));
    s.bind(4, expected_text(o));
    s.run();
  }
}

std::int64_t SemanticMap::add_frame(const MapFrame& f) {
  Statement s(db_->conn, path_, "INSERT INTO frames (path, stamp, robot, status, reason) VALUES (?1, ?2, ?3, ?4, ?5)");
  s.bind(1, f.path).bind(2, f.stamp).bind(3, f.robot).bind(4, f.status).bind(5, f.reason);
  s.run();
  return sqlite3_last_insert_rowid(db_->conn);
}

std::int64_t SemanticMap::add_observation(const MapObservation& o) {
  Statement s(db_->conn, path_,
              "INSERT INTO observations (frame_id, object_id, stamp, robot, label, state, score, runner_up, "
              "runner_up_score, rejected, points, truth, x, y, z, roll, pitch, yaw, fitness, rmse, angle_deg, seen_share, "
              "hidden_share, blocker_depth) "
              "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, "
              "?22, ?23, ?24)");
  s.bind(1, o.frame_id).bind(2, o.object_id).bind(3, o.stamp).bind(4, o.robot).bind(5, o.label).bind(6, o.state);
  s.bind(7, o.score).bind(8, o.runner_up).bind(9, o.runner_up_score).bind(10, std::int64_t{o.rejected});
  s.bind(11, static_cast<std::int64_t>(o.points)).bind(12, o.truth);
  if (o.pose) {
    const Eigen::Vector3d t = o.pose->W_T_O.translation();
    const Eigen::Vector3d rpy = rpy_deg_from_rotation(o.pose->W_T_O.linear());
    s.bind(13, t.x()).bind(14, t.y()).bind(15, t.z()).bind(16, rpy.x()).bind(17, rpy.y()).bind(18, rpy.z());
    s.bind(19, o.pose->fitness).bind(20, o.pose->rmse).bind(21, o.pose->angle_deg);
  } else {
    for (int i = 13; i <= 21; ++i) s.bind_null(i);
  }
  const auto bind_optional = [&s](int i, const std::optional<double>& v) {
    if (v && std::isfinite(*v)) s.bind(i, *v);
    else s.bind_null(i);
  };
  bind_optional(22, o.seen_share);
  bind_optional(23, o.hidden_share);
  bind_optional(24, o.blocker_depth);
  s.run();
  return sqlite3_last_insert_rowid(db_->conn);
}

std::int64_t SemanticMap::apply(const AlertEvent& e) {
  std::int64_t id = 0;
  const char* role = to_string(e.type);
  if (e.type == AlertEvent::Type::raised) {
    Statement s(db_->conn, path_,
                "INSERT INTO alerts (object_id, kind, raised, raised_robot, detail) VALUES (?1, ?2, ?3, ?4, ?5)");
    s.bind(1, e.object_id).bind(2, std::string(to_string(e.kind))).bind(3, e.stamp).bind(4, e.robot).bind(5, e.detail);
    s.run();
    id = sqlite3_last_insert_rowid(db_->conn);
  } else {
    Statement find(db_->conn, path_,
                   "SELECT id FROM alerts WHERE object_id = ?1 AND kind = ?2 AND cleared IS NULL AND source = '' ORDER BY id "
                   "DESC LIMIT 1");
    find.bind(1, e.object_id).bind(2, std::string(to_string(e.kind)));
    if (!find.step())
      throw Error(fmt::format("{}: no open {} alert of {} to clear", path_.string(), to_string(e.kind), e.object_id));
    id = find.int64(0);
    Statement s(db_->conn, path_, "UPDATE alerts SET cleared = ?2, cleared_robot = ?3, cleared_detail = ?4 WHERE id = ?1");
    s.bind(1, id).bind(2, e.stamp).bind(3, e.robot).bind(4, e.detail);
    s.run();
  }
  Statement link(db_->conn, path_,
                 "INSERT OR IGNORE INTO alert_observations (alert_id, observation_id, role) VALUES (?1, ?2, ?3)");
  for (const std::int64_t obs : e.evidence) {
    link.bind(1, id).bind(2, obs).bind(3, std::string(role));
    link.run();
  }
  return id;
}

void SemanticMap::save_track(const std::string& object_id, const ObjectTrack& track) {
  Statement s(db_->conn, path_,
              "INSERT INTO tracks (object_id, kind, open, streak, evidence, detail) VALUES (?1, ?2, ?3, ?4, ?5, ?6) "
              "ON CONFLICT (object_id, kind) DO UPDATE SET open = ?3, streak = ?4, evidence = ?5, detail = ?6");
  for (std::size_t i = 0; i < kAnomalyKinds; ++i) {
    const KindTrack& k = track.kinds[i];
    s.bind(1, object_id).bind(2, std::string(to_string(static_cast<AnomalyKind>(i))));
    s.bind(3, std::int64_t{k.open}).bind(4, std::int64_t{k.streak}).bind(5, ids_text(k.evidence)).bind(6, k.detail);
    s.run();
  }
  Statement ref(db_->conn, path_, "UPDATE objects SET reference_pose = ?2 WHERE id = ?1");
  ref.bind(1, object_id).bind(2, track.reference ? pose_text(*track.reference) : std::string());
  ref.run();
}

int SemanticMap::attempts(const std::string& subject) const {
  Statement s(db_->conn, path_, "SELECT count FROM attempts WHERE subject = ?1");
  s.bind(1, subject);
  return s.step() ? static_cast<int>(s.int64(0)) : 0;
}

void SemanticMap::begin_attempt(const std::string& subject) {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  Statement s(db_->conn, path_,
              "INSERT INTO attempts (subject, count, pid, host, started) VALUES (?1, 1, ?2, ?3, ?4) "
              "ON CONFLICT (subject) DO UPDATE SET count = count + 1, pid = ?2, host = ?3, started = ?4");
  s.bind(1, subject).bind(2, static_cast<std::int64_t>(::getpid())).bind(3, std::string(host));
  s.bind(4, static_cast<double>(std::time(nullptr)));
  // NORMAL: in WAL mode the commit is safe from a crash of the process, which is what this row is
  // for; the next FULL commit (the frame's) takes it to the disk too. 0.33 ms instead of 2.7 here.
  exec(db_->conn, path_, "PRAGMA synchronous = NORMAL");
  try {
    transaction([&] { s.run(); });
  } catch (...) {
    exec(db_->conn, path_, "PRAGMA synchronous = FULL");
    throw;
  }
  exec(db_->conn, path_, "PRAGMA synchronous = FULL");
}

void SemanticMap::end_attempt(const std::string& subject) {
  Statement s(db_->conn, path_, "DELETE FROM attempts WHERE subject = ?1");
  s.bind(1, subject);
  s.run();
}

bool SemanticMap::has_frame(const std::string& path, double stamp) const {
  Statement s(db_->conn, path_, "SELECT 1 FROM frames WHERE source = '' AND path = ?1 AND stamp = ?2");
  s.bind(1, path).bind(2, stamp);
  return s.step();
}

std::map<std::string, ObjectTrack> SemanticMap::load_tracks() const {
  std::map<std::string, ObjectTrack> out;
  Statement s(db_->conn, path_, "SELECT object_id, kind, open, streak, evidence, detail FROM tracks");
  while (s.step()) {
    KindTrack& k = out[s.text(0)].of(anomaly_kind_from_string(s.text(1)));
    k.open = s.int64(2) != 0;
    k.streak = static_cast<int>(s.int64(3));
    k.evidence = ids_from(s.text(4));
    k.detail = s.text(5);
  }
  Statement ref(db_->conn, path_, "SELECT id, reference_pose FROM objects WHERE reference_pose != ''");
  while (ref.step())
    if (const auto pose = pose_from(ref.text(1)); pose && out.count(ref.text(0))) out[ref.text(0)].reference = pose;
  return out;
}

std::vector<MapObject> SemanticMap::objects() const {
  std::vector<MapObject> out;
  Statement s(db_->conn, path_, "SELECT id, model, area, expected_state FROM objects ORDER BY rowid");
  while (s.step()) out.push_back({s.text(0), s.text(1), s.text(2), s.text(3), std::nullopt, {}});
  Statement last(db_->conn, path_,
                 (std::string("SELECT ") + kObservationColumns + "WHERE o.object_id = ?1 ORDER BY o.stamp DESC, o.id DESC LIMIT 1")
                     .c_str());
  for (auto& o : out) {
    last.bind(1, o.id);
    if (last.step()) o.last = observation_from(last);
    last.reset();
    o.open_alerts = alerts(true, o.id);
  }
  return out;
}

std::vector<MapObservation> SemanticMap::history(const std::string& object_id, std::size_t limit) const {
  std::vector<MapObservation> out;
  Statement s(db_->conn, path_,
              (std::string("SELECT ") + kObservationColumns +
               "WHERE o.object_id = ?1 ORDER BY o.stamp DESC, o.id DESC LIMIT ?2")
                  .c_str());
  s.bind(1, object_id).bind(2, limit == 0 ? std::int64_t{-1} : static_cast<std::int64_t>(limit));
  while (s.step()) out.push_back(observation_from(s));
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<MapAlert> SemanticMap::alerts(bool open_only, const std::string& object_id) const {
  std::string sql = std::string("SELECT ") + kAlertColumns + "WHERE (?1 = 0 OR cleared IS NULL) AND (?2 = '' OR object_id = ?2) ORDER BY raised, id";
  std::vector<MapAlert> out;
  Statement s(db_->conn, path_, sql.c_str());
  s.bind(1, std::int64_t{open_only}).bind(2, object_id);
  while (s.step()) out.push_back(alert_from(s));
  Statement ev(db_->conn, path_,
               "SELECT observation_id, role FROM alert_observations WHERE alert_id = ?1 ORDER BY observation_id");
  for (auto& a : out) {
    ev.bind(1, a.id);
    while (ev.step()) (ev.text(1) == "raised" ? a.raised_by : a.cleared_by).push_back(ev.int64(0));
    ev.reset();
  }
  return out;
}

void SemanticMap::for_each_observation(const std::function<void(const MapObservation&)>& f) const {
  Statement s(db_->conn, path_, (std::string("SELECT ") + kObservationColumns + "ORDER BY o.stamp, o.id").c_str());
  while (s.step()) f(observation_from(s));
}

std::vector<MapFrame> SemanticMap::skipped_frames() const {
  std::vector<MapFrame> out;
  Statement s(db_->conn, path_,
              "SELECT id, path, stamp, robot, status, reason FROM frames WHERE status = 'skipped' ORDER BY stamp, id");
  while (s.step()) out.push_back({s.int64(0), s.text(1), s.real(2), s.text(3), s.text(4), s.text(5)});
  return out;
}

MapCounts SemanticMap::counts() const {
  MapCounts c;
  Statement s(db_->conn, path_,
              "SELECT (SELECT count(*) FROM frames WHERE status = 'ok'), (SELECT count(*) FROM frames WHERE status = "
              "'skipped'), (SELECT count(*) FROM observations), (SELECT count(*) FROM alerts), (SELECT count(*) FROM "
              "alerts WHERE cleared IS NULL)");
  if (s.step()) {
    c.frames = static_cast<std::size_t>(s.int64(0));
    c.skipped = static_cast<std::size_t>(s.int64(1));
    c.observations = static_cast<std::size_t>(s.int64(2));
    c.alerts = static_cast<std::size_t>(s.int64(3));
    c.open_alerts = static_cast<std::size_t>(s.int64(4));
  }
  return c;
}

}  // namespace cbostm
