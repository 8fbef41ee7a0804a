// The fleet end to end: three robots patrol (cboscan patrol --publish, child processes) into their
// own maps and a server (cboscan fleet serve) merges them into a central map through a real
// Mosquitto on 127.0.0.1, while the link fails as a site's does (a fault proxy of our own, or the
// broker stopped) and processes are killed. After each case the central map holds exactly the
// union of the robots' maps, compared row by row; the counts are printed.
#include <cbostm/core/error.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/map/site_alerts.hpp>
#include <cbostm/match/site.hpp>

#include "fault_proxy.hpp"
#include "fleet_rows.hpp"
#include "mosquitto_broker.hpp"
#include "../map/patrol_scene.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <fmt/core.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <sys/wait.h>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

using cbostm::test::FaultPlan;
using cbostm::test::FaultProxy;
using cbostm::test::run_command;
using cbostm::test::spawn;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;
const std::vector<std::string> kRobots = {"r1", "r2", "r3"};
constexpr int kVisits = 48;  // 4 h of patrol per robot, one frame each 5 min: ext_1 goes missing at +2 h

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(s * 1000))); }

// Waits for a child for up to `seconds`; kills it if it is still there. Its exit status, or -1.
int wait_child(int pid, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(seconds * 1000));
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    sleep_s(0.02);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  ADD_FAILURE() << "child " << pid << " still running after " << seconds << " s: killed";
  return -1;
}

class Fleet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new TempDir;
    std::string site = cbostm::test::kPatrolSite;
    site.insert(site.find("objects:"), "  r3: { sensor: { xyz: [0.1, 0.0, 1.0], rpy: [-90, 0, -90] } }\n");
    data_->write("site.yaml", site);
    cbostm::test::record_patrol_templates(cbostm::load_site(*data_ / "site.yaml"), *data_ / "templates", 4);
    // Each robot its own patrol of the same site; their times interleave and r3's run earlier.
    const double shift[] = {0.0, 37.0, -290.0};
    for (std::size_t i = 0; i < kRobots.size(); ++i) {
      auto visits = cbostm::test::patrol_timeline(kVisits);
      for (auto& v : visits) {
        v.robot = kRobots[i];
        v.stamp += shift[i];
      }
      cbostm::test::write_patrol_stream(*data_ / ("stream_" + kRobots[i]), visits);
    }
  }
  static void TearDownTestSuite() { delete data_; }

  std::filesystem::path map_of(const std::string& robot) const { return dir_ / (robot + ".db"); }
  std::filesystem::path central() const { return dir_ / "central.db"; }

  std::string patrol(const std::string& robot, const std::string& url, double wait = 20) const {
    return fmt::format("{} patrol --quiet --site {} --templates {} --map {} --robot {} --utc-offset +00:00 --publish {} "
                       "--ack-timeout 1 --publish-wait {} {}",
                       kCboscan, (*data_ / "site.yaml").string(), (*data_ / "templates").string(),
                       map_of(robot).string(), robot, url, wait, (*data_ / ("stream_" + robot)).string());
  }
  int start_robot(const std::string& robot, const std::string& url) const {
    return spawn(patrol(robot, url) + " > /dev/null 2>> " + (dir_ / (robot + ".log")).string());
  }
  int start_server(const std::string& url) const {
    return spawn(fmt::format("{} fleet serve --broker {} --map {} --site {} 2>> {}", kCboscan, url, central().string(),
                             (*data_ / "site.yaml").string(), (dir_ / "serve.log").string()));
  }
  static void stop_server(int pid) {
    ::kill(pid, SIGTERM);
    EXPECT_EQ(wait_child(pid, 10), 0);
  }

  static std::size_t count(const std::filesystem::path& map, const std::string& table) {
    const std::string n = cbostm::test::one(map, "SELECT count(*) FROM " + table);
    return n.empty() ? 0 : std::stoul(n);
  }
  static std::size_t waiting(const std::filesystem::path& map) { return count(map, "outbox"); }
  // A patrol run again on the same inputs observes nothing twice and sends what was still waiting.
  void drain(const std::string& url) const {
    for (const auto& r : kRobots)
      for (int run = 0; run < 4 && waiting(map_of(r)) > 0; ++run) {
        const auto res = run_command(patrol(r, url, 15));
        EXPECT_EQ(res.exit_code, 0) << res.err;
      }
  }

  // The central map holds exactly the union of the robots' maps.
  void expect_union(const std::string& name) const {
    std::vector<std::filesystem::path> maps;
    for (const auto& r : kRobots) {
      maps.push_back(map_of(r));
      EXPECT_EQ(waiting(map_of(r)), 0u) << r << ": messages never acknowledged";
    }
    const auto want = cbostm::test::union_of(maps);
    const auto got = cbostm::test::map_rows(central());
    EXPECT_EQ(got.frames, want.frames);
    EXPECT_EQ(got.observations, want.observations);
    EXPECT_EQ(got.alerts, want.alerts);
    EXPECT_EQ(got.evidence, want.evidence);
    EXPECT_EQ(want.frames.size(), kRobots.size() * kVisits) << "every robot's every frame";
    EXPECT_GE(want.alerts.size(), kRobots.size()) << "ext_1 missing, seen by each robot";
    EXPECT_EQ(cbostm::test::one(central(), "SELECT count(*) FROM fleet_rejected"), "0");
    const std::string serve_log = slurp(dir_ / "serve.log");
    std::cout << fmt::format("[fleet] {}: robots' maps / central map: frames {}/{}, observations {}/{}, alerts {}/{}, "
                             "alert evidence {}/{}; server: {}\n",
                             name, want.frames.size(), got.frames.size(), want.observations.size(),
                             got.observations.size(), want.alerts.size(), got.alerts.size(), want.evidence.size(),
                             got.evidence.size(), last_summary(serve_log));
  }

  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  // The servers' "N messages merged, D duplicates, ..." lines, one per run of it.
  static std::string last_summary(const std::string& log) {
    std::string out;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
      if (const auto at = line.find(" duplicates, "); at != std::string::npos)
        out += (out.empty() ? "" : " | ") + line.substr(16, line.find(';') - 16);
    return out;
  }

  void run_all(const std::string& robot_url, const std::string& server_url) {
    const int server = start_server(server_url);
    std::vector<int> robots;
    for (const auto& r : kRobots) robots.push_back(start_robot(r, robot_url));
    for (const int p : robots) EXPECT_EQ(wait_child(p, 90), 0);
    drain(robot_url);
    stop_server(server);
  }

  static TempDir* data_;
  TempDir dir_;
  cbostm::test::MosquittoBroker broker_{dir_.path()};
};
TempDir* Fleet::data_ = nullptr;

TEST_F(Fleet, ThreeRobotsInterleavedOutOfOrderGiveOneSiteWideAlert) {
  // r1 straight to the broker, r2 through a slow link, r3 through one that cuts half its
  // connections: their messages arrive interleaved and late, and r3's stamps are the earliest.
  FaultProxy slow(broker_.port(), {false, 0.0, 0, 0.2, 1});
  FaultProxy cutting(broker_.port(), {false, 0.5, 4000, 0.0, 1});
  const int server = start_server(broker_.url());
  const std::vector<std::pair<std::string, std::string>> robots = {
      {"r3", cutting.url()}, {"r2", slow.url()}, {"r1", broker_.url()}};
  std::vector<int> pids;
  for (const auto& [r, url] : robots) pids.push_back(start_robot(r, url));
  for (const int p : pids) EXPECT_EQ(wait_child(p, 90), 0);
  for (const auto& [r, url] : robots)
    for (int run = 0; run < 4 && waiting(map_of(r)) > 0; ++run) (void)run_command(patrol(r, url, 15));
  stop_server(server);
  expect_union("three robots interleaved, out of order");
  const cbostm::SemanticMap map(central(), cbostm::SemanticMap::Access::read_only);
  const auto all = map.alerts();
  const auto site = cbostm::site_alerts(all);
  std::size_t missing = 0;
  for (const auto& a : site)
    if (a.object_id == "ext_1" && a.kind == "missing") {
      ++missing;
      EXPECT_EQ(a.robots.size(), 3u) << "one alert, not three";
    }
  EXPECT_EQ(missing, 1u);
  std::cout << fmt::format("[fleet] site-wide view: {} alerts of the robots are {} site alerts; the proxy cut {} of {} "
                           "connections\n",
                           all.size(), site.size(), cutting.cuts(), cutting.accepted());
  const auto shown = run_command(kCboscan + " map alerts --map " + central().string());
  EXPECT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_NE(shown.out.find("(3 alerts)"), std::string::npos) << shown.out;
  const auto per_robot = run_command(kCboscan + " map alerts --per-robot --map " + central().string());
  EXPECT_EQ(per_robot.exit_code, 0) << per_robot.err;
  EXPECT_EQ(std::count(per_robot.out.begin(), per_robot.out.end(), '\n'), static_cast<long>(all.size()));
  // The other map commands read a central map as any map; the csv names each observation's robot.
  for (const std::string cmd : {"show", "history ext_1", "export --format json"}) {
    const auto r = run_command(kCboscan + " map " + cmd + " --map " + central().string());
    EXPECT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
  }
  const auto csv = run_command(kCboscan + " map export --format csv --map " + central().string());
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')), "file,object,model,truth,predicted,score,robot");
  for (const auto& r : kRobots) EXPECT_NE(csv.out.find("," + r + "\n"), std::string::npos) << r;
}

TEST_F(Fleet, BrokerDownForPartOfTheRun) {
  broker_.stop();
  const int server = start_server(broker_.url());
  std::vector<int> robots;
  for (const auto& r : kRobots) robots.push_back(start_robot(r, broker_.url()));
  sleep_s(2.5);  // the robots patrol on, their outboxes grow
  broker_.start();
  for (const int p : robots) EXPECT_EQ(wait_child(p, 90), 0);
  drain(broker_.url());
  stop_server(server);
  expect_union("broker down for the first 2.5 s");
}

TEST_F(Fleet, ThirtyPercentOfConnectionsCutMidMessage) {
  // Robots and server both through links that cut 30 % of their connections after 1..1000 bytes
  // (a frame's message is about 350): mid-message, mostly. The robots' link also drops every
  // connection every 0.4 s (a robot roaming between access points), so that they make many.
  const FaultPlan plan{false, 0.3, 1000, 0.0, 3};
  FaultProxy robots(broker_.port(), plan);
  FaultProxy server(broker_.port(), {false, 0.3, 1000, 0.0, 4});
  std::atomic<bool> done{false};
  std::thread roaming([&] {
    while (!done) {
      sleep_s(0.35);
      robots.set_plan({true, plan.cut_share, plan.cut_after_max, 0.0, plan.seed});
      sleep_s(0.05);
      robots.set_plan(plan);
    }
  });
  run_all(robots.url(), server.url());
  done = true;
  roaming.join();
  expect_union("30 % of connections cut mid-message");
  std::cout << fmt::format("[fleet] cut mid-message: robots' link {} of {} connections (each also dropped within "
                           "0.4 s), server's {} of {}\n",
                           robots.cuts(), robots.accepted(), server.cuts(), server.accepted());
  EXPECT_GT(robots.cuts() + server.cuts(), 0u);
}

TEST_F(Fleet, LongLatency) {
  // 1.5 s each way against a 1 s ack timeout (minutes of latency against a timeout of a minute, scaled
  // down): every window is sent again before its ack can come; the server drops the copies.
  FaultProxy slow(broker_.port(), {false, 0.0, 0, 1.5, 5});
  run_all(slow.url(), broker_.url());
  expect_union("1.5 s latency each way");
}

TEST_F(Fleet, RobotKilledMidSend) {
  // r1's link is slow (0.3 s each way), so that messages are in flight when it is killed, halfway
  // through its patrol.
  FaultProxy slow(broker_.port(), {false, 0.0, 0, 0.3, 6});
  const int server = start_server(broker_.url());
  const int victim = start_robot("r1", slow.url());
  std::vector<int> others = {start_robot("r2", broker_.url()), start_robot("r3", broker_.url())};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (count(map_of("r1"), "frames") < kVisits / 2 && std::chrono::steady_clock::now() < deadline) sleep_s(0.01);
  ::kill(victim, SIGKILL);
  ::waitpid(victim, nullptr, 0);
  const auto before = waiting(map_of("r1"));
  const auto frames_before = count(map_of("r1"), "frames");
  EXPECT_GT(before, 0u) << "killed with nothing in flight";
  EXPECT_LT(frames_before, static_cast<std::size_t>(kVisits)) << "killed after its patrol";
  for (const int p : others) EXPECT_EQ(wait_child(p, 90), 0);
  drain(broker_.url());  // r1 patrols again: the rest of its frames, and what was waiting
  stop_server(server);
  std::cout << fmt::format("[fleet] r1 killed after {} of its {} frames, {} messages waiting in its outbox\n",
                           frames_before, kVisits, before);
  expect_union("robot SIGKILL mid-send, run again");
}

TEST_F(Fleet, ServerKilledMidMerge) {
  // The robots on thin links (8 KB/s each, about 20 messages a second), so that the messages come
  // while the server is killed and restarted, not all before.
  FaultProxy thin(broker_.port(), {false, 0.0, 0, 0.0, 7, 8000.0});
  int server = start_server(broker_.url());
  std::vector<int> robots;
  for (const auto& r : kRobots) robots.push_back(start_robot(r, thin.url()));
  std::vector<std::string> at;
  for (int kill = 1; kill <= 3; ++kill) {
    // Killed while it merges: once the central map holds another 30 frames.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    std::size_t frames = 0;
    while (std::chrono::steady_clock::now() < deadline &&
           (frames = count(central(), "frames")) < 30u * kill)
      sleep_s(0.01);
    at.push_back(std::to_string(frames));
    ::kill(server, SIGKILL);
    ::waitpid(server, nullptr, 0);
    sleep_s(0.3);
    server = start_server(broker_.url());  // the same client id: the broker kept its messages
  }
  sleep_s(0.5);
  for (const int p : robots) EXPECT_EQ(wait_child(p, 90), 0);
  drain(thin.url());
  stop_server(server);
  std::cout << fmt::format("[fleet] server killed with {} frames in the central map\n", fmt::join(at, ", then "));
  expect_union("server SIGKILL mid-merge three times");
}

}  // namespace

namespace {

// A broker as a site runs it: TLS with a certificate of a CA made here by openssl, and a password.
TEST_F(Fleet, TlsAndPasswordAsOnASite) {
  const auto tls = dir_ / "tls";
  std::filesystem::create_directories(tls);
  const std::string d = tls.string();
  const auto made = run_command(fmt::format(
      "cd {} && openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=cbostm-test-ca -keyout ca.key -out ca.crt && "
      "openssl req -newkey rsa:2048 -nodes -subj /CN=127.0.0.1 -addext subjectAltName=IP:127.0.0.1 -keyout server.key "
      "-out server.csr && openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key -CAcreateserial -days 2 "
      "-copy_extensions copy -out server.crt && chmod 644 server.key && printf 's3cret\\n' > password && "
      "touch passwd && mosquitto_passwd -b passwd robot s3cret && chmod 644 passwd",
      d));
  ASSERT_EQ(made.exit_code, 0) << made.err;
  cbostm::test::MosquittoBroker site(
      tls, fmt::format("cafile {0}/ca.crt\ncertfile {0}/server.crt\nkeyfile {0}/server.key\nallow_anonymous false\n"
                       "password_file {0}/passwd\n",
                       d));
  const std::string url = "mqtts://127.0.0.1:" + std::to_string(site.port());
  const std::string login = fmt::format(" --tls-ca {0}/ca.crt --username robot --password-file {0}/password", d);
  const int server = spawn(fmt::format("{} fleet serve --broker {} --map {} --site {}{} 2>> {}", kCboscan, url,
                                       central().string(), (*data_ / "site.yaml").string(), login,
                                       (dir_ / "serve.log").string()));
  // Without the password the broker refuses the robot: it patrols on, and its messages wait.
  const std::string plain = patrol("r1", url, 2) + " --tls-ca " + d + "/ca.crt";
  const auto refused = run_command(plain);
  EXPECT_EQ(refused.exit_code, 0) << refused.err;
  EXPECT_NE(refused.err.find(std::to_string(kVisits) + " still waiting"), std::string::npos) << refused.err;
  const auto r = run_command(patrol("r1", url) + login);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(waiting(map_of("r1")), 0u) << r.err;
  stop_server(server);
  const auto want = cbostm::test::map_rows(map_of("r1")), got = cbostm::test::map_rows(central());
  EXPECT_EQ(got, want);
  std::cout << fmt::format("[fleet] TLS + password: frames {}/{}, observations {}/{}, alerts {}/{}; refused without "
                           "the password: {}\n",
                           want.frames.size(), got.frames.size(), want.observations.size(), got.observations.size(),
                           want.alerts.size(), got.alerts.size(), cbostm::one_line(refused.err));
}

}  // namespace
