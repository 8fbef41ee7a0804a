// A crash-only patrol with real processes: a stream with a bad frame of every kind made here runs to
// the end, and a frame the process dies on is refused after PatrolRunner::kMaxAttempts deaths
// instead of stopping the patrol for good.
//
// The death is made deterministic without any hook in the program: the test holds a write lease
// (fcntl F_SETLEASE) on one regular frame file, so the patrol's open(2) of it blocks until the
// lease is released or the kernel breaks it (lease-break-time, 45 s by default), and the test
// SIGKILLs the patrol while it waits there, as the OOM killer or a reader crash would.
#include <cbostm/io/frame_io.hpp>
#include <cbostm/map/patrol_runner.hpp>

#include "map_rows.hpp"
#include "patrol_scene.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <random>
#include <thread>

namespace {

using cbostm::test::one;
using cbostm::test::run_command;
using cbostm::test::spawn;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string stamp_name(const char* robot, double stamp, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%.3f%s", robot, stamp, ext);
  return buf;
}

class CrashOnlyPatrol : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("site.yaml", cbostm::test::kPatrolSite);
    const cbostm::Site site = cbostm::load_site(dir_ / "site.yaml");
    cbostm::test::record_patrol_templates(site, dir_ / "templates", 2);
    // Every `present` template of ext_1 points at a reference cloud that is garbage: the object
    // gets no pose, with the reason, and the run goes on.
    std::ofstream(dir_ / "templates" / "ext_1" / "bad_reference.pcd") << "# .PCD v0.7\nFIELDS x y z\n\x01\x02garbage";
    for (const auto& e : std::filesystem::directory_iterator(dir_ / "templates" / "ext_1")) {
      if (e.path().extension() != ".yaml") continue;
      std::ifstream in(e.path());
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (has(text, "label: \"present\"")) std::ofstream(e.path(), std::ios::app) << "reference: \"bad_reference.pcd\"\n";
    }
    const double t0 = cbostm::test::kPatrolStart;
    cbostm::test::write_patrol_stream(dir_ / "stream", cbostm::test::patrol_timeline(8));
    const auto good = dir_ / "stream" / stamp_name("r1", t0, ".pcd");
    std::ifstream in(good, std::ios::binary);
    const std::string pcd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

    const auto bad = [&](double dt, const char* ext, const std::string& content) {
      const auto p = dir_ / "stream" / stamp_name("r1", t0 + dt, ext);
      std::ofstream(p, std::ios::binary) << content;
      bad_.push_back(p);
    };
    bad(1, ".pcd", pcd.substr(0, pcd.size() / 2));                  // truncated in its data
    bad(2, ".pcd", pcd.substr(0, 120));                             // truncated in its header
    std::mt19937_64 rng(7);
    std::string noise(5000, '\0');
    for (char& c : noise) c = static_cast<char>(rng());
    bad(3, ".pcd", noise);                                          // garbage
    bad(4, ".ply", noise);
    bad(5, ".pcd", "");                                             // empty
    bad(6, ".ply", "");
    bad(7, ".ply", pcd);                                            // wrong extension: a PCD named .ply
    bad(8, ".pcd", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                   "property float z\nend_header\n1 2 3\n");        // and a PLY named .pcd
    bad(9, ".pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                   "WIDTH 4000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4000000000\nDATA binary\n" +
                       std::string(64, '\0'));                      // a huge claim in the header
    bad(10, ".pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                    "WIDTH 100000000\nHEIGHT 100000000\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10000000000000000\n"
                    "DATA ascii\n1 2 3\n");
    bad(11, ".pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                    "WIDTH 50000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 50000000\nDATA binary_compressed\n" +
                        std::string("\x10\x00\x00\x00\x00\x2d\x31\x01", 8) + std::string(8, '\0'));
    bad(12, ".ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n" + std::string(24, '\0'));
    cbostm::Frame nan_frame;  // well formed, every point NaN: nothing in view
    nan_frame.points.assign(640, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
    nan_frame.width = 640;
    cbostm::write_pcd(dir_ / "stream" / stamp_name("r1", t0 + 13, ".pcd"), nan_frame);
    bad_.push_back(dir_ / "stream" / stamp_name("r1", t0 + 13, ".pcd"));
    // The frame the process dies on: a good frame, between good frames.
    deadly_ = dir_ / "stream" / stamp_name("r1", t0 + 601, ".pcd");
    std::filesystem::copy_file(good, deadly_);
  }

  [[nodiscard]] std::string patrol(const std::filesystem::path& map, const std::string& redirect = "") const {
    return kCboscan + " patrol --site " + (dir_ / "site.yaml").string() + " --templates " +
           (dir_ / "templates").string() + " --map " + map.string() + " --utc-offset +00:00 " +
           (dir_ / "stream").string() + redirect;
  }

  TempDir dir_;
  std::vector<std::filesystem::path> bad_;
  std::filesystem::path deadly_;
};

TEST_F(CrashOnlyPatrol, AFrameTheProcessDiesOnIsRefusedAndEveryBadFrameIsRecorded) {
  ASSERT_EQ(cbostm::PatrolRunner::kMaxAttempts, 2) << "docs/patrol.md gives the number";
  TempDir out;
  const auto map = out / "map.db";
  std::signal(SIGIO, SIG_IGN);  // the lease break is signalled to the holder; it must not end the test
  const int lease = ::open(deadly_.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(lease, 0);
  if (::fcntl(lease, F_SETLEASE, F_WRLCK) != 0) {
    ::close(lease);
    GTEST_SKIP() << "no file leases on this file system";
  }
  const std::string subject_sql =
      "SELECT count FROM attempts WHERE subject LIKE 'frame %" + deadly_.filename().string() + " @ %'";
  // Like a supervisor, restart the patrol whenever it dies: on the leased frame (killed by the test,
  // twice) or on any other bad frame that still crashes a reader (bounded: kMaxAttempts deaths each).
  int other_deaths = 0;
  for (int death = 1; death <= cbostm::PatrolRunner::kMaxAttempts;) {
    const pid_t pid = spawn(patrol(map, " >/dev/null 2>" + (out / "run.err").string()));
    ASSERT_GT(pid, 0);
    // Bounded: the lease holds the open for 45 s at most; the test gives up after 60.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    int status = 0;
    bool exited = false;
    while (one(map, subject_sql) != std::to_string(death) && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (exited) {
      ASSERT_TRUE(WIFSIGNALED(status)) << "the patrol ended before it reached the frame; stderr in " << (out / "run.err");
      ASSERT_LE(++other_deaths, cbostm::PatrolRunner::kMaxAttempts * static_cast<int>(bad_.size()));
      continue;
    }
    ASSERT_EQ(one(map, subject_sql), std::to_string(death));
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status));
    ++death;
  }
  RecordProperty("deaths_on_other_bad_frames", other_deaths);
  // The third run does not open the frame again: it refuses it, with the reason, and goes on.
  auto r = run_command(patrol(map));
  ::close(lease);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "skipped " + deadly_.string() + ": " + deadly_.string() +
                             ": refused: the process died while reading or classifying it 2 times"))
      << r.err;
  EXPECT_EQ(one(map, "SELECT status FROM frames WHERE path = '" + deadly_.string() + "'"), "skipped");
  EXPECT_EQ(one(map, "SELECT count(*) FROM attempts"), "0") << "nothing is left half done";
  EXPECT_EQ(one(map, "PRAGMA integrity_check"), "ok");

  // Every bad frame is recorded as skipped with a reason naming it; every good one processed.
  for (const auto& p : bad_) {
    const std::string reason = one(map, "SELECT reason FROM frames WHERE status = 'skipped' AND path = '" + p.string() + "'");
    EXPECT_TRUE(has(reason, p.filename().string())) << p << ": '" << reason << "'";
  }
  EXPECT_EQ(one(map, "SELECT count(*) FROM frames WHERE status = 'ok'"), "8");
  EXPECT_EQ(one(map, "SELECT count(*) FROM frames WHERE status = 'skipped'"), std::to_string(bad_.size() + 1));
  // The bad reference cost ext_1 its pose only, with the reason on the log.
  EXPECT_TRUE(has(r.err, "ext_1: no pose: ") && has(r.err, "bad_reference.pcd")) << r.err;
  EXPECT_EQ(one(map, "SELECT count(*) FROM observations WHERE object_id = 'ext_1'"), "4");

  // And a restart does nothing again.
  r = run_command(patrol(map));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "0 frames processed, 0 skipped, " + std::to_string(8 + bad_.size() + 1) + " already in the map"))
      << r.err;
}

}  // namespace
