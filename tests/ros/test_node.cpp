// cbostm_node for real: rosmaster on 127.0.0.1, the node started by its launch file, a bag made
// from a simulated patrol (`cboscan synth --patrol`) with its TF played by `rosbag play`, and what
// the node publishes held against the truth and against `cboscan patrol` on the same frames.
#include <cbostm/inspector.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/map/patrol_input.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/synth/sensor_model.hpp>

#include "map_rows.hpp"
#include "ros_harness.hpp"
#ifdef CBOSTM_MOSQUITTO_BROKER
#include "fleet_rows.hpp"
#include "mosquitto_broker.hpp"
#endif
#include "run_command.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using cbostm::test::rows;
using cbostm::test::run_command;
using cbostm::test::TempDir;

const std::string kCboscan = CBOSTM_CBOSCAN;
const fs::path kNodeDir = CBOSTM_NODE_DIR;  // the build's ROS package: cbostm_node, package.xml, cbostm.launch
const std::string kTopic = "/camera/depth/points";

// Quoted for the shell. Appended piece by piece: "'" + s + "'" trips GCC 12's -Wrestrict (a false alarm).
std::string q(const fs::path& p) {
  std::string s = "'";
  s += p.string();
  s += '\'';
  return s;
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 0;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

// A process in a session of its own (roslaunch starts children), stopped with SIGINT as a user
// would, then SIGKILL if it does not end in time.
class Process {
 public:
  explicit Process(const std::string& command) : pid_(cbostm::test::spawn("setsid " + command)) {}
  ~Process() { stop(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  [[nodiscard]] bool running() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }
  // Waits up to `timeout` for it to end by itself: its exit status, or -1 while it still runs.
  int wait(std::chrono::seconds timeout) {
    if (pid_ <= 0) return status_;
    const auto until = std::chrono::steady_clock::now() + timeout;
    int st = 0;
    while (std::chrono::steady_clock::now() < until) {
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }
  // The exit status, or -1 when it had to be killed.
  int stop(std::chrono::seconds grace = std::chrono::seconds(20)) {
    if (pid_ <= 0) return status_;
    ::kill(-pid_, SIGINT);
    const auto until = std::chrono::steady_clock::now() + grace;
    int st = 0;
    while (std::chrono::steady_clock::now() < until) {
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(-pid_, SIGKILL);
    ::waitpid(pid_, &st, 0);
    pid_ = -1;
    return status_ = -1;
  }

 private:
  int pid_ = -1;
  int status_ = -1;
};

template <class Pred>
bool wait_for(Pred pred, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return pred();
}

namespace rh = cbostm::test::ros_harness;

class RosNode : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new TempDir;
    const fs::path d = data_->path();
    auto r = run_command(kCboscan + " synth --patrol --out " + q(d / "sim") +
                         " --seed 11 --hours 0.15 --visit-seconds 60 --train 3 --robots 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& obj : fs::directory_iterator(d / "sim" / "templates-train"))
      for (const auto& label : fs::directory_iterator(obj.path())) {
        r = run_command(kCboscan + " record " + q(label.path()) + " --site " + q(d / "sim" / "site.yaml") +
                        " --object " + obj.path().filename().string() + " --label " + label.path().filename().string() +
                        " --templates " + q(d / "templates"));
        ASSERT_EQ(r.exit_code, 0) << r.err;
      }
    for (const auto& info : cbostm::list_patrol_frames({d / "sim" / "stream"}).frames)
      frames_->push_back(info);
    ASSERT_GE(frames_->size(), 8u);
  }
  static void TearDownTestSuite() {
    delete data_;
    frames_->clear();
  }
  static TempDir* data_;
  static std::vector<cbostm::PatrolFrameInfo>* frames_;
};
TempDir* RosNode::data_ = nullptr;
std::vector<cbostm::PatrolFrameInfo>* RosNode::frames_ = new std::vector<cbostm::PatrolFrameInfo>;

// What the node published while one bag played, and the map it wrote.
struct NodeRun {
  std::vector<std::string> states;
  fs::path map;
};

// One bag played: how many answers the node has given in all once it is done, what to do then, and
// what to do before it plays (the node is up).
struct Playback {
  fs::path bag;
  std::size_t answers = 0;
  std::function<void()> after;
  std::function<void()> before;
};

// Starts rosmaster and the node (through its launch file, with the template store `templates`) on
// 127.0.0.1, plays each bag with rosbag play and waits for its answers on /cbostm/states, and stops
// both, as a user would (SIGINT).
void run_node(const fs::path& d, const std::string& name, const fs::path& templates, const std::string& launch_args,
              const std::vector<Playback>& bags, NodeRun& run) {
  const fs::path dir = d / name;
  fs::create_directories(dir);
  const int port = free_port();
  ASSERT_GT(port, 0);
  ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port)).c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOME", (dir / "ros_home").c_str(), 1);
  ::setenv("ROS_PACKAGE_PATH", kNodeDir.c_str(), 1);
  Process master("rosmaster --core -p " + std::to_string(port) + " > " + q(dir / "master.log") + " 2>&1");
  std::unique_ptr<rh::StringListener> listener;
  try {
    listener = std::make_unique<rh::StringListener>("/cbostm/states", 60);
  } catch (const std::exception& e) {
    FAIL() << e.what() << "; rosmaster says:\n" << text_of(dir / "master.log");
  }
  run.map = dir / "node.db";
  Process node("roslaunch " + q(kNodeDir / "cbostm.launch") + " site:=" + q(d / "sim" / "site.yaml") +
               " templates:=" + q(templates) + " map:=" + q(run.map) + " robot:=r1 " + launch_args +
               " tf_cache:=7200 queue_size:=100 utc_offset_minutes:=0 > " + q(dir / "node.log") + " 2>&1");
  ASSERT_TRUE(wait_for([&] { return listener->has_publisher(); }, std::chrono::seconds(90)))
      << "the node did not come up:\n"
      << text_of(dir / "node.log") << "\nrosnode list: " << run_command("timeout 20 rosnode list").out
      << "\nrostopic info: " << run_command("timeout 20 rostopic info /cbostm/states 2>&1").out;
  for (const Playback& p : bags) {
    if (p.before) p.before();
    const auto play = run_command("rosbag play --quiet --wait-for-subscribers " + q(p.bag));
    ASSERT_EQ(play.exit_code, 0) << play.err;
    EXPECT_TRUE(wait_for([&] { return listener->received().size() >= p.answers; }, std::chrono::seconds(120)));
    if (p.after) p.after();
  }
  EXPECT_TRUE(node.running()) << "the node died on the way:\n" << text_of(dir / "node.log");
  EXPECT_NE(node.stop(), -1) << "the node did not stop on SIGINT:\n" << text_of(dir / "node.log");
  run.states = listener->received();
}

// The latencies of the processed answers; the skipped ones' reasons.
void read_states(const std::vector<std::string>& states, std::vector<double>& latencies,
                 std::vector<std::string>& skipped) {
  for (const std::string& s : states) {
    if (s.find("\"status\":\"skipped\"") != std::string::npos) {
      skipped.push_back(s);
      continue;
    }
    EXPECT_NE(s.find("\"status\":\"processed\""), std::string::npos) << s;
    const auto at = s.find("\"latency_ms\":");
    ASSERT_NE(at, std::string::npos) << s;
    latencies.push_back(std::stod(s.substr(at + 13)));
  }
  std::sort(latencies.begin(), latencies.end());
  if (!latencies.empty())
    std::printf("cbostm_node latency (message in to state out), %zu frames: median %.1f ms, max %.1f ms\n",
                latencies.size(), latencies[latencies.size() / 2], latencies.back());
}

const char* kByStamp =
    "SELECT printf('%.3f', o.stamp), o.object_id, o.label, printf('%.6f', o.score) FROM observations o "
    "ORDER BY o.stamp, o.object_id";

// Every frame answered and one more message skipped naming `skipped_because`, and the node's map
// that of `cboscan patrol` on the same frames (the PCDs), label for label and score for score.
void expect_the_patrols_answers(const fs::path& d, const NodeRun& run, std::size_t frames,
                                const std::string& skipped_because) {
  ASSERT_EQ(run.states.size(), frames + 1);
  std::vector<double> latencies;
  std::vector<std::string> skipped;
  read_states(run.states, latencies, skipped);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_NE(skipped[0].find(skipped_because), std::string::npos) << skipped[0];
  const fs::path cli_map = run.map.parent_path() / "cli.db";
  const auto patrol = run_command(kCboscan + " patrol --quiet --site " + q(d / "sim" / "site.yaml") + " --templates " +
                                  q(d / "templates") + " --map " + q(cli_map) + " --utc-offset +00:00 " +
                                  q(d / "sim" / "stream"));
  ASSERT_EQ(patrol.exit_code, 0) << patrol.err;
  EXPECT_EQ(rows(run.map, kByStamp), rows(cli_map, kByStamp));
}

TEST_F(RosNode, PublishesWhatThePatrolFindsFromABagAndKeepsGoingPastBadMessages) {
  const fs::path d = data_->path();
  const cbostm::Site site = cbostm::load_site(d / "sim" / "site.yaml");

  // The bag: the robot's base in the map on /tf per frame, the camera on the base on /tf_static,
  // the clouds; bag time 0.3 s apart (the stamps are a minute apart). Two bad clouds in the middle:
  // one in a frame TF does not know, one without z (TF can place it).
  const fs::path bag_path = d / "clouds.bag";
  const std::size_t bad_at = frames_->size() / 2;
  std::vector<rh::BagStep> steps;
  for (std::size_t i = 0; i < frames_->size(); ++i) {
    const cbostm::PatrolFrameInfo& f = (*frames_)[i];
    ASSERT_TRUE(f.base_pose.has_value());
    const cbostm::Frame frame = cbostm::read_frame(f.path);
    rh::BagStep step{{{*f.base_pose, "map", "base_link", f.stamp}}, {}, {}, {}};
    step.clouds.push_back({frame.points, frame.width, frame.height, f.stamp, "camera_depth_optical_frame", true});
    if (i == bad_at) {
      step.tf.push_back({*f.base_pose, "map", "base_link", f.stamp + 2});  // TF has it: the cloud alone is wrong
      step.clouds.push_back({frame.points, frame.width, frame.height, f.stamp + 1, "nowhere", true});
      step.clouds.push_back({frame.points, frame.width, frame.height, f.stamp + 2, "camera_depth_optical_frame", false});
    }
    steps.push_back(std::move(step));
  }
  rh::write_bag(bag_path, {kTopic, "", "", ""}, {site.robot("r1").R_T_S, "base_link", "camera_depth_optical_frame", 0},
                steps, 0.3);
  NodeRun run;
  run_node(d, "clouds", d / "templates", "points:=" + kTopic, {{bag_path, frames_->size() + 2, {}, {}}}, run);
  if (HasFatalFailure()) return;

  // Every message answered, the two bad ones skipped with their reasons.
  ASSERT_EQ(run.states.size(), frames_->size() + 2);
  std::vector<double> latencies;
  std::vector<std::string> skipped;
  read_states(run.states, latencies, skipped);
  ASSERT_EQ(skipped.size(), 2u);
  EXPECT_NE(skipped[0].find("no transform from 'nowhere' to 'map'"), std::string::npos) << skipped[0];
  EXPECT_NE(skipped[1].find("PointCloud2 has no field 'z'"), std::string::npos) << skipped[1];

  // The node's map holds what `cboscan patrol` finds in the same frames, label for label and score
  // for score, and the states agree with the simulator's truth.
  const fs::path cli_map = d / "cli.db";
  const auto patrol = run_command(kCboscan + " patrol --quiet --site " + q(d / "sim" / "site.yaml") + " --templates " +
                                  q(d / "templates") + " --map " + q(cli_map) + " --utc-offset +00:00 " +
                                  q(d / "sim" / "stream"));
  ASSERT_EQ(patrol.exit_code, 0) << patrol.err;
  const auto from_node = rows(run.map, kByStamp);
  EXPECT_EQ(from_node, rows(cli_map, kByStamp));
  EXPECT_GE(from_node.size(), frames_->size());
  EXPECT_EQ(rows(run.map, "SELECT count(*) FROM frames WHERE status = 'skipped'"), std::vector<std::string>{"2"});

  std::size_t right = 0, judged = 0;
  for (const cbostm::PatrolFrameInfo& f : *frames_) {
    if (f.truth_object.empty()) continue;
    const auto got = rows(run.map, "SELECT label FROM observations WHERE object_id = '" + f.truth_object +
                                       "' AND abs(stamp - " + std::to_string(f.stamp) + ") < 1e-3");
    ++judged;
    if (got.size() == 1 && got[0] == f.truth_label) ++right;
  }
  ASSERT_GT(judged, 0u);
  std::printf("cbostm_node against the truth: %zu of %zu frames right\n", right, judged);
  EXPECT_GE(static_cast<double>(right) / judged, 0.8);

  // Beside the node's latency, for docs/ros.md: the library's one call on the same frames, read
  // beforehand (what the node adds is TF, the conversion, the map's transaction and ROS).
  const cbostm::Inspector inspector(d / "sim" / "site.yaml", d / "templates");
  std::vector<double> inspect_ms;
  for (const cbostm::PatrolFrameInfo& f : *frames_) {
    const cbostm::Frame frame = cbostm::read_frame(f.path);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = inspector.inspect(frame, site.sensor_pose("r1", *f.base_pose));
    inspect_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_TRUE(r.ok()) << r.message;
  }
  std::sort(inspect_ms.begin(), inspect_ms.end());
  std::printf("cbostm::Inspector::inspect on the same frames: median %.1f ms, max %.1f ms\n",
              inspect_ms[inspect_ms.size() / 2], inspect_ms.back());
}

// The same frames as a depth camera driver publishes them without a cloud: 16UC1 millimetre
// images with their CameraInfo. The simulated frames are pinhole images in whole millimetres, so
// the node's answers are those of the clouds, label for label and score for score. One image of
// another encoding in the middle is skipped, naming it.
TEST_F(RosNode, DepthImagesWithCameraInfoGiveTheCloudsAnswers) {
  const fs::path d = data_->path();
  const cbostm::Site site = cbostm::load_site(d / "sim" / "site.yaml");
  const cbostm::synth::SensorModel sensor;
  const rh::CameraInfo K{static_cast<std::uint32_t>(sensor.width), static_cast<std::uint32_t>(sensor.height),
                         sensor.fx(), sensor.fy(), sensor.cx(), sensor.cy()};
  const fs::path bag_path = d / "images.bag";
  std::vector<rh::BagStep> steps;
  for (std::size_t i = 0; i < frames_->size(); ++i) {
    const cbostm::PatrolFrameInfo& f = (*frames_)[i];
    const cbostm::Frame frame = cbostm::read_frame(f.path);
    rh::BagStep step{{{*f.base_pose, "map", "base_link", f.stamp}}, {}, {}, {}};
    rh::DepthImage image{std::vector<std::uint16_t>(frame.points.size(), 0), frame.width, frame.height, f.stamp,
                         "camera_depth_optical_frame", "16UC1"};
    for (std::size_t k = 0; k < frame.points.size(); ++k)
      if (frame.points[k].allFinite()) image.depth[k] = static_cast<std::uint16_t>(std::lround(frame.points[k].z() * 1000));
    step.images.push_back(image);
    if (i == frames_->size() / 2) {
      step.tf.push_back({*f.base_pose, "map", "base_link", f.stamp + 1});  // TF has it: the image alone is wrong
      image.encoding = "rgb8";
      image.stamp += 1;
      step.images.push_back(image);
    }
    steps.push_back(std::move(step));
  }
  rh::write_bag(bag_path, {"", "/camera/depth/image_raw", "/camera/depth/camera_info", ""},
                {site.robot("r1").R_T_S, "base_link", "camera_depth_optical_frame", 0}, steps, 0.3, K);
  NodeRun run;
  run_node(d, "images", d / "templates",
           "depth_image:=/camera/depth/image_raw camera_info:=/camera/depth/camera_info",
           {{bag_path, frames_->size() + 1, {}, {}}}, run);
  if (HasFatalFailure()) return;
  expect_the_patrols_answers(d, run, frames_->size(), "rgb8");
}

// The same frames as compressed_depth_image_transport sends them over a robot's Wi-Fi (16UC1 in a
// PNG after a 12-byte header): the clouds' answers again. One of another codec (RVL) is skipped,
// naming its format.
TEST_F(RosNode, CompressedDepthGivesTheCloudsAnswers) {
  const fs::path d = data_->path();
  const cbostm::Site site = cbostm::load_site(d / "sim" / "site.yaml");
  const cbostm::synth::SensorModel sensor;
  const cbostm::PinholeIntrinsics K{static_cast<std::uint32_t>(sensor.width), static_cast<std::uint32_t>(sensor.height),
                                    sensor.fx(), sensor.fy(), sensor.cx(), sensor.cy()};
  const fs::path bag_path = d / "compressed.bag";
  std::vector<rh::BagStep> steps;
  for (std::size_t i = 0; i < frames_->size(); ++i) {
    const cbostm::PatrolFrameInfo& f = (*frames_)[i];
    const cbostm::Frame frame = cbostm::read_frame(f.path);
    std::vector<std::uint16_t> mm(frame.points.size(), 0);
    for (std::size_t k = 0; k < frame.points.size(); ++k)
      if (frame.points[k].allFinite()) mm[k] = static_cast<std::uint16_t>(std::lround(frame.points[k].z() * 1000));
    const fs::path png = d / "compressed_frame.png";
    cbostm::write_depth_png(png, {reinterpret_cast<const std::uint8_t*>(mm.data()), frame.width, frame.height,
                                  std::size_t{frame.width} * 2, cbostm::DepthPixel::u16, false});
    std::ifstream in(png, std::ios::binary);
    std::vector<std::uint8_t> data(12, 0);  // the transport's header: its format and quantisation, unused for 16UC1
    data.insert(data.end(), std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    rh::BagStep step{{{*f.base_pose, "map", "base_link", f.stamp}}, {}, {}, {}};
    step.compressed.push_back({data, f.stamp, "camera_depth_optical_frame"});
    if (i == frames_->size() / 2) {
      step.tf.push_back({*f.base_pose, "map", "base_link", f.stamp + 1});
      step.compressed.push_back({data, f.stamp + 1, "camera_depth_optical_frame", "16UC1; compressedDepth rvl"});
    }
    steps.push_back(std::move(step));
  }
  rh::write_bag(bag_path, {"", "", "/camera/depth/camera_info", "/camera/depth/image_raw/compressedDepth"},
                {site.robot("r1").R_T_S, "base_link", "camera_depth_optical_frame", 0}, steps, 0.3,
                {K.width, K.height, K.fx, K.fy, K.cx, K.cy});
  NodeRun run;
  run_node(d, "compressed", d / "templates",
           "compressed_depth:=/camera/depth/image_raw/compressedDepth camera_info:=/camera/depth/camera_info",
           {{bag_path, frames_->size() + 1, {}, {}}}, run);
  if (HasFatalFailure()) return;
  expect_the_patrols_answers(d, run, frames_->size(), "compressedDepth rvl");
}

// Templates recorded while the node runs are used from the next frames on: a node started on an
// empty store skips the first frames ("no templates"), and once the store is filled (and
// ~reload_period has passed) it answers the rest as `cboscan patrol` does.
TEST_F(RosNode, TemplatesRecordedWhileItRunsAreUsed) {
  const fs::path d = data_->path();
  const cbostm::Site site = cbostm::load_site(d / "sim" / "site.yaml");
  const std::size_t half = frames_->size() / 2;
  std::vector<rh::BagStep> first, second;
  for (std::size_t i = 0; i < frames_->size(); ++i) {
    const cbostm::PatrolFrameInfo& f = (*frames_)[i];
    const cbostm::Frame frame = cbostm::read_frame(f.path);
    rh::BagStep step{{{*f.base_pose, "map", "base_link", f.stamp}}, {}, {}, {}};
    step.clouds.push_back({frame.points, frame.width, frame.height, f.stamp, "camera_depth_optical_frame", true});
    (i < half ? first : second).push_back(std::move(step));
  }
  const rh::Transform mount{site.robot("r1").R_T_S, "base_link", "camera_depth_optical_frame", 0};
  rh::write_bag(d / "first.bag", {kTopic, "", "", ""}, mount, first, 0.3);
  rh::write_bag(d / "second.bag", {kTopic, "", "", ""}, mount, second, 0.3);
  const fs::path store = d / "reload" / "templates";
  fs::create_directories(store);
  NodeRun run;
  run_node(d, "reload", store, "points:=" + kTopic + " reload_period:=0.5",
           {{d / "first.bag", half,
             [&] {
               fs::copy(d / "templates", store, fs::copy_options::recursive);
               std::this_thread::sleep_for(std::chrono::seconds(4));  // 8 reload periods
             },
             {}},
            {d / "second.bag", frames_->size(), {}, {}}},
           run);
  if (HasFatalFailure()) return;
  ASSERT_EQ(run.states.size(), frames_->size());
  for (std::size_t i = 0; i < run.states.size(); ++i) {
    const bool skipped = run.states[i].find("\"status\":\"skipped\"") != std::string::npos;
    EXPECT_EQ(skipped, i < half) << i << ": " << run.states[i];
    if (skipped) {
      EXPECT_NE(run.states[i].find("no templates"), std::string::npos) << run.states[i];
    }
  }
  // The frames after the reload, as the patrol answers them with the full store.
  const fs::path cli_map = d / "reload" / "cli.db";
  const auto patrol = run_command(kCboscan + " patrol --quiet --site " + q(d / "sim" / "site.yaml") + " --templates " +
                                  q(d / "templates") + " --map " + q(cli_map) + " --utc-offset +00:00 " +
                                  q(d / "sim" / "stream"));
  ASSERT_EQ(patrol.exit_code, 0) << patrol.err;
  const std::string after = "SELECT printf('%.3f', o.stamp), o.object_id, o.label, printf('%.6f', o.score) FROM "
                            "observations o WHERE o.stamp >= " + std::to_string((*frames_)[half].stamp - 1e-3) +
                            " ORDER BY o.stamp, o.object_id";
  const auto from_node = rows(run.map, after);
  EXPECT_FALSE(from_node.empty());
  EXPECT_EQ(from_node, rows(cli_map, after));
}

#ifdef CBOSTM_MOSQUITTO_BROKER
// ~publish for real: a Mosquitto on 127.0.0.1, `cboscan fleet serve` as a child, the node with its
// broker and robot name, a bag played. Every frame the node commits (the skipped one too) goes
// through the broker to the central map: once the server has stopped (--idle-exit), it holds
// exactly the node's own map's frames, observations, alerts and their evidence, row by row, and
// the node's outbox is empty (each row left it on the server's acknowledgement).
TEST_F(RosNode, PublishesItsMapToTheFleetServerThroughMqtt) {
  const auto started = std::chrono::steady_clock::now();
  const fs::path d = data_->path();
  const fs::path dir = d / "publish";
  fs::create_directories(dir);
  const fs::path site_file = d / "sim" / "site.yaml";
  const cbostm::Site site = cbostm::load_site(site_file);

  // The patrol's frames, and one cloud in a frame TF does not know: the node skips it, and a
  // skipped frame is sent too.
  const fs::path bag_path = d / "publish.bag";
  std::vector<rh::BagStep> steps;
  for (std::size_t i = 0; i < frames_->size(); ++i) {
    const cbostm::PatrolFrameInfo& f = (*frames_)[i];
    ASSERT_TRUE(f.base_pose.has_value());
    const cbostm::Frame frame = cbostm::read_frame(f.path);
    rh::BagStep step{{{*f.base_pose, "map", "base_link", f.stamp}}, {}, {}, {}};
    step.clouds.push_back({frame.points, frame.width, frame.height, f.stamp, "camera_depth_optical_frame", true});
    if (i == frames_->size() / 2) {
      step.tf.push_back({*f.base_pose, "map", "base_link", f.stamp + 1});
      step.clouds.push_back({frame.points, frame.width, frame.height, f.stamp + 1, "nowhere", true});
    }
    steps.push_back(std::move(step));
  }
  rh::write_bag(bag_path, {kTopic, "", "", ""}, {site.robot("r1").R_T_S, "base_link", "camera_depth_optical_frame", 0},
                steps, 0.3);

  // Declared before the node's run: stopped after it, also when an assertion gives up on the way.
  cbostm::test::MosquittoBroker broker(dir);
  if (HasFatalFailure()) return;
  const fs::path central = dir / "central.db";
  const fs::path node_map = dir / "node.db";  // run_node's map for "publish"
  const fs::path serve_log = dir / "serve.log";
  std::unique_ptr<Process> server;
  const auto waiting = [&] { return cbostm::test::one(node_map, "SELECT count(*) FROM outbox"); };
  NodeRun run;
  run_node(d, "publish", d / "templates", "points:=" + kTopic + " publish:=" + broker.url(),
           {{bag_path, frames_->size() + 1,
             // Every frame answered: the outbox empties once the server has merged and acknowledged.
             [&] {
               EXPECT_TRUE(wait_for([&] { return waiting() == "0"; }, std::chrono::seconds(30)))
                   << "the node's outbox still holds " << waiting() << " messages\nthe server says:\n"
                   << text_of(serve_log);
             },
             // The node is up: the server starts now, so that its --idle-exit counts from the frames.
             [&] {
               server = std::make_unique<Process>(kCboscan + " fleet serve --broker " + broker.url() + " --map " +
                                                  q(central) + " --site " + q(site_file) + " --idle-exit 10 > " +
                                                  q(serve_log) + " 2>&1");
             }}},
           run);
  if (HasFatalFailure()) return;
  ASSERT_TRUE(server);
  const int served = server->wait(std::chrono::seconds(30));  // 10 s after the last message
  EXPECT_EQ(served, 0) << "fleet serve did not end by --idle-exit (-1) or failed:\n" << text_of(serve_log);
  server.reset();

  ASSERT_EQ(run.states.size(), frames_->size() + 1);
  EXPECT_EQ(waiting(), "0") << "messages the central map never acknowledged";
  const auto want = cbostm::test::map_rows(node_map), got = cbostm::test::map_rows(central);
  EXPECT_EQ(want.frames.size(), frames_->size() + 1) << "every frame in the node's map, the skipped one too";
  EXPECT_GE(want.observations.size(), frames_->size());
  EXPECT_EQ(got.frames, want.frames);
  EXPECT_EQ(got.observations, want.observations);
  EXPECT_EQ(got.alerts, want.alerts);
  EXPECT_EQ(got.evidence, want.evidence);
  EXPECT_EQ(cbostm::test::one(central, "SELECT count(*) FROM frames WHERE status = 'skipped'"), "1");
  EXPECT_EQ(cbostm::test::one(central, "SELECT count(*) FROM fleet_rejected"), "0");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("cbostm_node ~publish: central map frames %zu/%zu, observations %zu/%zu, alerts %zu/%zu, evidence "
              "%zu/%zu (central/node), outbox %s, %.1f s\n",
              got.frames.size(), want.frames.size(), got.observations.size(), want.observations.size(),
              got.alerts.size(), want.alerts.size(), got.evidence.size(), want.evidence.size(), waiting().c_str(),
              seconds);
  EXPECT_LT(seconds, 90);
}
#endif

}  // namespace
