// cboscan patrol: classify each frame of a patrol as it comes, keep the semantic map, and print the
// alerts it raises and clears as JSON lines (docs/patrol.md).
#include "bag_input.hpp"
#include "broker_options.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include <cbostm/bag/bag_frames.hpp>
#include <cbostm/map/bag_truth.hpp>
#include <cbostm/core/error.hpp>
#include <cbostm/fleet/fleet_publisher.hpp>
#include <cbostm/map/map_export.hpp>
#include <cbostm/map/map_outbox.hpp>
#include <cbostm/map/patrol_runner.hpp>

#include <fmt/core.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <thread>

namespace cboscan {
namespace {

struct PatrolOptions {
  std::vector<std::string> inputs;
  std::string site;
  std::string map;
  std::string templates;
  std::string robot;
  std::string utc_offset;
  std::string watch;
  double poll = 1.0;
  double idle_exit = 0.0;
  std::string on_alert;
  bool quiet = false;
  BagInputOptions bag;
  std::string publish;  // mqtt://HOST:PORT: send the map's outbox to the fleet (docs/fleet.md)
  double publish_wait = 10.0;
  double ack_timeout = 3.0;
  BrokerCli fleet;
};

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// "+01:00", "-0530", "0" -> minutes east of UTC.
int parse_utc_offset(const std::string& s) {
  static const std::regex re(R"(([+-])?(\d{1,2}):?(\d{2})?)");
  std::smatch m;
  if (!std::regex_match(s, m, re)) throw cbostm::Error(fmt::format("--utc-offset: '{}' is not like +01:00", s));
  const int minutes = std::stoi(m[2]) * 60 + (m[3].matched ? std::stoi(m[3]) : 0);
  if (minutes > 14 * 60) throw cbostm::Error(fmt::format("--utc-offset: '{}' is beyond 14 hours", s));
  return m[1] == "-" ? -minutes : minutes;
}

std::string link_state(const cbostm::PublisherStatus& p) {
  if (p.connected) return "connected, no acknowledgement yet";
  return "not connected" + (p.last_error.empty() ? std::string() : ": " + cbostm::one_line(p.last_error));
}

struct Totals {
  std::size_t processed = 0, skipped = 0, already = 0, raised = 0, cleared = 0;
};

class Loop {
 public:
  Loop(const PatrolOptions& o, const cbostm::Site& site, cbostm::TemplateStore& store, cbostm::SemanticMap& map,
       cbostm::PatrolConfig config)
      : o_(o), site_(site), store_(store), runner_(site, store, map, std::move(config)) {
    report_store_problems();
    report_scoring();
  }

  void frame(const cbostm::PatrolFrameInfo& info) {
    refresh();
    report(runner_.process(info), info.path.string());
  }

  // A message of a rosbag: a frame with its pose from the bag's TF, or a refusal recorded as skipped.
  void message(cbostm::BagMessage&& m, const cbostm::BagTruth& truth) {
    refresh();
    if (!m.frame) {
      count(runner_.skip(m.name, m.stamp, m.refusal), m.name);
      return;
    }
    if (const std::string note = tf_offset_note(m); !note.empty() && !o_.quiet)
      fmt::print(stderr, "cboscan: patrol: {}\n", cbostm::one_line(note));
    // The map knows a message as skip() would know its name: "/abs/X.bag:/topic@stamp".
    cbostm::StreamFrameInfo info{cbostm::patrol_frame_key(m.name), m.stamp, o_.robot, {}, {}};
    if (const cbostm::BagTruth::Span* t = truth.at(m.stamp)) {
      info.truth_object = t->object;
      info.truth_label = t->label;
    }
    report(runner_.process(*m.frame, m.frame->W_T_S, info), m.name);
  }

  void refused(const std::filesystem::path& path, const std::string& reason) {
    double stamp = 0.0;
    if (const auto s = cbostm::stamp_from_file_name(path)) stamp = *s;
    count(runner_.skip(path, stamp, reason), path);
  }

  [[nodiscard]] const Totals& totals() const { return totals_; }

 private:
  void refresh() {
    if (runner_.refresh_templates()) {
      if (!o_.quiet) fmt::print(stderr, "cboscan: patrol: templates reloaded: {} in {}\n", store_.all().size(),
                                cbostm::one_line(store_.dir().string()));
      report_store_problems();
      report_scoring();
    }
  }

  void report(const cbostm::PatrolOutcome& r, const std::string& shown) {
    count(r, shown);
    if (!o_.quiet)
      for (const auto& why : r.no_pose) fmt::print(stderr, "cboscan: patrol: {}\n", cbostm::one_line(shown + ": " + why));
    for (const auto& e : r.events) emit(e, shown);
  }

  void count(const cbostm::PatrolOutcome& r, const std::filesystem::path& path) {
    switch (r.status) {
      case cbostm::PatrolOutcome::Status::processed: ++totals_.processed; break;
      case cbostm::PatrolOutcome::Status::already_in_map: ++totals_.already; break;
      case cbostm::PatrolOutcome::Status::skipped:
        ++totals_.skipped;
        fmt::print(stderr, "cboscan: patrol: skipped {}\n", cbostm::one_line(path.string() + ": " + r.reason));
        break;
    }
  }

  void emit(const cbostm::AlertEvent& e, const std::string& frame) {
    const std::string line = cbostm::alert_event_json(e, site_.object(e.object_id).model, frame);
    (e.type == cbostm::AlertEvent::Type::raised ? totals_.raised : totals_.cleared)++;
    fmt::print("{}\n", line);
    std::fflush(stdout);
    if (o_.on_alert.empty()) return;
    // The hook gets the alert on stdin; its failure is logged, never stops the patrol.
    std::fflush(nullptr);
    FILE* p = popen(o_.on_alert.c_str(), "w");
    if (!p) {
      fmt::print(stderr, "cboscan: patrol: --on-alert: cannot run '{}'\n", o_.on_alert);
      return;
    }
    std::fputs((line + "\n").c_str(), p);
    const int status = pclose(p);
    if (status != 0) fmt::print(stderr, "cboscan: patrol: --on-alert '{}' exited with status {}\n", o_.on_alert, status);
  }

  void report_store_problems() {
    for (const auto& p : store_.problems())
      if (reported_.insert(p).second) fmt::print(stderr, "cboscan: patrol: template refused: {}\n", cbostm::one_line(p));
  }

  // What `score: auto` chose for each object, and templates that alone set an `auto` reject
  // threshold, at start and after each reload.
  void report_scoring() {
    if (o_.quiet) return;
    for (const auto& obj : site_.objects)
      if (const auto* m = runner_.classifier().matcher(obj.id)) {
        if (m->scoring_choice())
          fmt::print(stderr, "cboscan: patrol: {}: score auto: {}\n", obj.id, *m->scoring_choice());
        if (m->threshold_outlier()) fmt::print(stderr, "cboscan: patrol: warning: {}\n", *m->threshold_outlier());
      }
  }

  const PatrolOptions& o_;
  const cbostm::Site& site_;
  cbostm::TemplateStore& store_;
  cbostm::PatrolRunner runner_;
  Totals totals_;
  std::set<std::string> reported_;  // one line per refused template file, not one per frame
};

// Follows a directory: a file is taken once its size and mtime held still for one poll (a robot may
// still be writing it); files are taken in time order within each poll.
void watch(const PatrolOptions& o, Loop& loop) {
  std::map<std::filesystem::path, std::pair<std::uintmax_t, std::filesystem::file_time_type>> pending;
  std::set<std::filesystem::path> taken;
  auto last_new = std::chrono::steady_clock::now();
  while (!g_stop) {
    std::vector<std::filesystem::path> ready;
    std::error_code ec;
    for (auto it = std::filesystem::recursive_directory_iterator(o.watch, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
      const auto& p = it->path();
      if (!it->is_regular_file(ec) || !cbostm::is_frame_file(p) || taken.count(p)) continue;
      const auto now = std::make_pair(it->file_size(ec), it->last_write_time(ec));
      const auto seen = pending.find(p);
      if (seen != pending.end() && seen->second == now) {
        ready.push_back(p);
        pending.erase(seen);
      } else {
        pending[p] = now;
      }
    }
    if (!ready.empty()) {
      last_new = std::chrono::steady_clock::now();
      const auto list = cbostm::list_patrol_frames(ready);
      for (const auto& [path, reason] : list.refused) loop.refused(path, reason);
      for (const auto& f : list.frames) {
        if (g_stop) break;
        loop.frame(f);
      }
      taken.insert(ready.begin(), ready.end());
    }
    if (o.idle_exit > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_new).count() > o.idle_exit)
      break;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll));
  }
}

void run(const PatrolOptions& o) {
  if (o.inputs.empty() && o.watch.empty()) throw cbostm::Error("patrol: give INPUT frames or directories, or --watch DIR");
  if (!o.publish.empty()) {  // before the map is touched
    if (o.robot.empty()) throw cbostm::Error("patrol: --publish needs --robot: the name the central map knows this robot by");
    if (!cbostm::mqtt_available())
      throw cbostm::Error("patrol: --publish: this cbostm was built without MQTT (libmosquitto); see docs/fleet.md");
  }
  const cbostm::Site site = cbostm::load_site(o.site);
  if (!o.robot.empty()) (void)site.robot(o.robot);
  cbostm::TemplateStore store(templates_dir(o.templates, site), cbostm::TemplateStore::OnBadFile::skip);
  cbostm::SemanticMap map(o.map);
  std::unique_ptr<cbostm::FleetPublisher> publisher;
  if (!o.publish.empty()) {
    map.enable_outbox();  // from now on, for good: each frame committed queues its message
    cbostm::PublisherConfig pc;
    pc.broker = o.fleet.broker;
    pc.broker.url = o.publish;
    pc.robot = o.robot;
    pc.topic_prefix = topic_prefix(o.fleet, o.site);
    pc.ack_timeout = o.ack_timeout;
    publisher = std::make_unique<cbostm::FleetPublisher>(pc, o.map);
  }
  cbostm::PatrolConfig config;
  config.default_robot = o.robot;
  if (!o.utc_offset.empty()) config.clock.utc_offset_minutes = parse_utc_offset(o.utc_offset);
  Loop loop(o, site, store, map, config);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::filesystem::path> frame_inputs, bags;
  for (const auto& in : o.inputs) (cbostm::is_bag_file(in) ? bags : frame_inputs).emplace_back(in);
  if (!frame_inputs.empty()) {
    const auto list = cbostm::list_patrol_frames(frame_inputs);
    if (list.frames.empty() && list.refused.empty() && bags.empty())
      throw cbostm::Error("patrol: no .pcd, .ply, depth image or .bag frames in the inputs");
    for (const auto& [path, reason] : list.refused) loop.refused(path, reason);
    std::optional<ProgressBar> bar;
    if (list.frames.size() > 1) bar.emplace(list.frames.size(), "patrol", o.quiet);
    for (const auto& f : list.frames) {
      if (g_stop) break;
      loop.frame(f);
      if (bar) bar->tick(f.path.string());
    }
  }
  for (const auto& path : bags) {
    if (g_stop) break;
    // The map knows a message as /abs/FILE.bag:/topic@stamp. A bag that cannot be read at all is
    // recorded as refused, as an unreadable frame file is, and the patrol goes on.
    const auto bag_path = std::filesystem::absolute(path).lexically_normal();
    bool in_loop = false;  // an error of the patrol itself (the map cannot be written) stops it
    try {
      const cbostm::BagReader bag(bag_path);
      const cbostm::BagTruth truth = cbostm::read_bag_truth(bag_path);  // X.bag.truth.yaml, for scoring
      bag.read(o.bag.read_options(bag, site), [&](cbostm::BagMessage&& m) {
        in_loop = true;
        loop.message(std::move(m), truth);
        in_loop = false;
        return !g_stop;
      });
    } catch (const cbostm::Error& e) {
      if (in_loop) throw;
      loop.refused(bag_path, e.what());
    }
  }
  if (!o.watch.empty() && !g_stop) watch(o, loop);
  if (publisher) {
    // What is not acknowledged stays in the outbox and goes with the next run.
    (void)publisher->wait_drained(g_stop ? 0.0 : o.publish_wait);
    const cbostm::PublisherStatus p = publisher->status();
    publisher.reset();
    const std::size_t waiting = cbostm::MapOutbox(o.map).size();  // as it is now, not as last seen
    if (!o.quiet || waiting > 0)
      fmt::print(stderr, "cboscan: patrol: fleet: {} sent ({} go-backs), acknowledged up to seq {}, {} still waiting{}\n",
                 p.published, p.resends, p.acked, waiting,
                 waiting == 0 ? "" : fmt::format(" (they go with the next run; {})", link_state(p)));
  }
  const Totals& t = loop.totals();
  if (!o.quiet)
    fmt::print(stderr,
               "cboscan: patrol: {} frames processed, {} skipped, {} already in the map; {} alerts raised, {} cleared; "
               "{:.1f} s{}\n",
               t.processed, t.skipped, t.already, t.raised, t.cleared,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
               g_stop ? " (stopped by a signal)" : "");
}

}  // namespace

void add_patrol_command(CLI::App& app) {
  auto o = std::make_shared<PatrolOptions>();
  CLI::App* cmd = app.add_subcommand("patrol", "Inspect a patrol's frames, keep the semantic map and raise alerts");
  cmd->footer(
      "Frames are taken in time order. A frame's time is its sidecar's `stamp:` (NAME.truth.yaml or NAME.yaml),\n"
      "else a time in its file name (frame_20121214T142255.814212.pcd, r1_1765540800.250.pcd), else its mtime.\n"
      "Its robot is the sidecar's `robot:`, else --robot. Alerts go to stdout as JSON lines; the log to stderr.\n"
      "A depth image needs a sidecar with robot and base_pose, and its camera: camera_info.yaml or camera.json\n"
      "beside it, else the robot's sensor.intrinsics in the site file (docs/file-formats.md).\n"
      "A frame already in the map is skipped, so a patrol can be restarted on the same inputs (docs/patrol.md).\n"
      "A ROS bag (.bag) gives every message of --topic, its pose from the bag's TF in the site's world_frame;\n"
      "a message without one is recorded as skipped (docs/file-formats.md).");
  cmd->add_option("inputs", o->inputs,
                  "Frames (.pcd, .ply, depth images .png .tif .pgm), directories of frames, or ROS bags (.bag)");
  cmd->add_option("--site", o->site, "Site file (YAML)")->required();
  cmd->add_option("--map", o->map, "Semantic map (SQLite database; created if missing)")->required();
  cmd->add_option("--templates", o->templates,
                  "Template store directory (default: templates/ beside the site file); re-read when it changes");
  cmd->add_option("--robot", o->robot, "Robot of frames whose sidecar names none");
  cmd->add_option("--utc-offset", o->utc_offset,
                  "Local time for the `during` windows as an offset from UTC, e.g. +01:00 (default: the TZ of the process)");
  cmd->add_option("--watch", o->watch, "Follow this directory as a robot writes frames into it")->check(CLI::ExistingDirectory);
  cmd->add_option("--poll", o->poll, "With --watch: seconds between looks at the directory")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 3600.0));
  cmd->add_option("--idle-exit", o->idle_exit, "With --watch: stop after this many seconds without a new frame (0 = never)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--on-alert", o->on_alert, "Shell command run for each alert event, with its JSON line on stdin");
  cmd->add_flag("--quiet", o->quiet, "Log only skipped frames and refused templates; no progress");
  o->bag.add_to(*cmd);
  cmd->add_option("--publish", o->publish,
                  "Send each frame's observations and alerts to the fleet's broker, mqtt://HOST:PORT or mqtts:// "
                  "(needs --robot; docs/fleet.md)");
  cmd->add_option("--publish-wait", o->publish_wait,
                  "With --publish, at the end: seconds to wait for the server's acknowledgements")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  cmd->add_option("--ack-timeout", o->ack_timeout,
                  "With --publish: seconds without an acknowledgement before unacknowledged messages are sent again")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 3600.0));
  add_broker_options(*cmd, o->fleet);
  cmd->callback([o] { run(*o); });
}

}  // namespace cboscan
