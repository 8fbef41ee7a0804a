#include "node_core.hpp"

#include <cbostm/core/error.hpp>
#include <cbostm/core/frame_view.hpp>
#include <cbostm/fleet/fleet_publisher.hpp>
#include <cbostm/inspector.hpp>
#include <cbostm/map/map_export.hpp>
#include <cbostm/map/patrol_runner.hpp>
#include <cbostm/map/semantic_map.hpp>
#include <cbostm/match/site.hpp>
#include <cbostm/match/template_store.hpp>

#include <cbostm/bag/message_frames.hpp>

#include <fmt/core.h>

#include <bit>
#include <map>
#include <system_error>

namespace cbostm_node {
namespace {

std::filesystem::file_time_type mtime_of(const std::filesystem::path& p) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(p, ec);
  return ec ? std::filesystem::file_time_type::min() : t;
}

const CloudInput::Field* field_named(const CloudInput& c, const char* name) {
  for (const auto& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// x, y and z as float32 in this machine's byte order, within the points: the cloud can be read in
// place. Anything else (float64, the other byte order, a layout that does not add up) goes through
// the bag component's decoder, which converts it or says what is wrong.
std::optional<cbostm::PointLayout> in_place_layout(const CloudInput& c) {
  const bool native = c.big_endian == (std::endian::native == std::endian::big);
  const CloudInput::Field* xyz[3] = {field_named(c, "x"), field_named(c, "y"), field_named(c, "z")};
  for (const auto* f : xyz)
    if (!native || !f || f->datatype != 7 || f->count != 1 || std::uint64_t{f->offset} + 4 > c.point_step) return {};
  if (c.width == 0 || c.height == 0 || std::uint64_t{c.width} * c.point_step > c.row_step ||
      std::uint64_t{c.row_step} * c.height > c.size)
    return {};
  return cbostm::PointLayout{c.point_step, xyz[0]->offset, xyz[1]->offset, xyz[2]->offset};
}

cbostm::bag::MessageHeader header_of(const FrameStamp& at) {
  cbostm::bag::MessageHeader h;
  h.sec = static_cast<std::uint32_t>(at.stamp);
  h.nsec = static_cast<std::uint32_t>((at.stamp - h.sec) * 1e9);
  return h;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

// The site, its templates and the runner: replaced together when the site file changes.
struct Pipeline {
  cbostm::Site site;
  std::filesystem::file_time_type site_mtime;
  std::unique_ptr<cbostm::TemplateStore> store;
  std::unique_ptr<cbostm::PatrolRunner> runner;
};

struct NodeCore::State {
  NodeConfig config;
  std::string world_frame;
  cbostm::SemanticMap map;
  std::unique_ptr<cbostm::FleetPublisher> publisher;  // with ~publish; stops before the map closes
  std::unique_ptr<Pipeline> pipeline;
  std::map<std::string, ObjectStatus> last;  // per object, as last seen
  cbostm::ReadLimits limits = cbostm::ReadLimits::from_environment();

  explicit State(NodeConfig c) : config(std::move(c)), map(open_map(config.map)) {
    if (config.fleet.url.empty()) return;
    if (config.robot.empty()) throw cbostm::Error("~publish needs ~robot: the name the central map knows this robot by");
    map.enable_outbox();  // before the runner: each frame it commits queues its message
    cbostm::PublisherConfig pc;
    pc.broker = config.fleet;
    pc.robot = config.robot;
    pc.topic_prefix = config.topic_prefix.empty() ? cbostm::default_topic_prefix(config.site.stem().string())
                                                  : config.topic_prefix;
    publisher = std::make_unique<cbostm::FleetPublisher>(pc, config.map);
  }

  static const std::filesystem::path& open_map(const std::filesystem::path& p) {
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    return p;
  }

  std::unique_ptr<Pipeline> load() {
    auto p = std::make_unique<Pipeline>();
    p->site_mtime = mtime_of(config.site);
    p->site = cbostm::load_site(config.site);
    const std::filesystem::path dir =
        config.templates.empty() ? config.site.parent_path() / "templates" : config.templates;
    p->store = std::make_unique<cbostm::TemplateStore>(dir, cbostm::TemplateStore::OnBadFile::skip);
    cbostm::PatrolConfig pc;
    pc.default_robot = config.robot;
    pc.clock.utc_offset_minutes = config.utc_offset_minutes;
    p->runner = std::make_unique<cbostm::PatrolRunner>(p->site, *p->store, map, pc);
    return p;
  }

  // A depth image with its camera: back-projected, classified and recorded, or skipped with why.
  FrameReport image(const cbostm::bag::ImageMessage& m, const cbostm::bag::CameraInfoMessage& camera,
                    const std::string& camera_topic, const Eigen::Isometry3d& W_T_S, const FrameStamp& at) {
    const cbostm::StreamFrameInfo stream{at.key, at.stamp, config.robot, {}, {}};
    cbostm::Frame frame;
    try {
      frame = cbostm::bag::image_to_frame(m, camera, camera_topic, at.key, limits);
    } catch (const cbostm::Error& e) {
      return answer(pipeline->runner->skip(stream, e.what()), at);
    }
    return answer(pipeline->runner->process(frame, W_T_S, stream), at);
  }

  FrameReport answer(const cbostm::PatrolOutcome& out, const FrameStamp& at) {
    FrameReport r;
    r.processed = out.status == cbostm::PatrolOutcome::Status::processed;
    r.reason = out.reason;
    const cbostm::Site& site = pipeline->site;
    for (const cbostm::AlertEvent& e : out.events) {
      const cbostm::ObjectSpec* spec = site.find_object(e.object_id);
      r.alerts.push_back(cbostm::alert_event_json(e, spec ? spec->model : std::string(), at.key));
    }
    for (const cbostm::ObjectInspection& o : out.objects) {
      ObjectStatus& s = last[o.object_id()];
      s.seen = true;
      s.label = o.label;
      s.state = o.state;
      s.runner_up = o.match.runner_up;
      s.runner_up_score = o.match.runner_up_score;
      s.score = o.match.score;
      s.points = o.match.points;
      s.rejected = o.match.rejected;
      s.pose_status = cbostm::to_string(o.pose_status);
      s.alert = false;
      for (const auto& k : pipeline->runner->detector().track(o.object_id()).kinds) s.alert = s.alert || k.open;
      r.seen.push_back(o.object_id());
    }
    r.latency_ms = ms_since(at.received);
    r.states_json =
        cbostm::frame_answer_json({at.key, at.stamp, cbostm::to_string(out.status), out.reason, r.latency_ms, out.objects});
    return r;
  }
};

NodeCore::NodeCore(NodeConfig config) : s_(std::make_unique<State>(std::move(config))) {
  s_->pipeline = s_->load();
  s_->world_frame = s_->config.world_frame.empty() ? s_->pipeline->site.world_frame : s_->config.world_frame;
}

NodeCore::~NodeCore() = default;

const NodeConfig& NodeCore::config() const { return s_->config; }
const std::string& NodeCore::world_frame() const { return s_->world_frame; }
std::size_t NodeCore::template_count() const { return s_->pipeline->runner->classifier().template_count(); }

std::vector<ObjectStatus> NodeCore::objects() const {
  std::vector<ObjectStatus> out;
  for (const cbostm::ObjectSpec& o : s_->pipeline->site.objects) {
    const auto it = s_->last.find(o.id);
    ObjectStatus s = it == s_->last.end() ? ObjectStatus{} : it->second;
    s.id = o.id;
    s.model = o.model;
    s.W_T_A = o.area.W_T_A();
    s.size = o.area.size;
    out.push_back(std::move(s));
  }
  return out;
}

FrameReport NodeCore::process(const CloudInput& cloud, const Eigen::Isometry3d& W_T_S, const FrameStamp& at) {
  cbostm::PatrolRunner& runner = *s_->pipeline->runner;
  const cbostm::StreamFrameInfo info{at.key, at.stamp, s_->config.robot, {}, {}};
  if (const auto layout = in_place_layout(cloud)) {
    cbostm::FrameView view(cloud.data, cloud.width, cloud.height, *layout, cloud.row_step);
    view.source = at.key;
    return s_->answer(runner.process(view, W_T_S, info), at);
  }
  cbostm::bag::CloudMessage m;
  m.header = header_of(at);
  m.width = cloud.width;
  m.height = cloud.height;
  m.big_endian = cloud.big_endian;
  m.point_step = cloud.point_step;
  m.row_step = cloud.row_step;
  for (const auto& f : cloud.fields) m.fields.push_back({f.name, f.offset, f.datatype, f.count});
  m.data.assign(cloud.data, cloud.data + cloud.size);
  cbostm::Frame frame;
  try {
    frame = cbostm::bag::cloud_to_frame(m, at.key, s_->limits);
  } catch (const cbostm::Error& e) {
    return skip(at, e.what());
  }
  return s_->answer(runner.process(frame, W_T_S, info), at);
}

FrameReport NodeCore::process(const DepthInput<cbostm::bag::ImageMessage>& depth, const Eigen::Isometry3d& W_T_S,
                              const FrameStamp& at) {
  return s_->image(depth.image, depth.camera, depth.camera_topic, W_T_S, at);
}

FrameReport NodeCore::process(const DepthInput<cbostm::bag::CompressedImageMessage>& depth,
                              const Eigen::Isometry3d& W_T_S, const FrameStamp& at) {
  cbostm::bag::ImageMessage decoded;
  try {
    decoded = cbostm::bag::decode_compressed_depth(depth.image, at.key, s_->limits);
  } catch (const cbostm::Error& e) {
    return skip(at, e.what());
  }
  return s_->image(decoded, depth.camera, depth.camera_topic, W_T_S, at);
}

FrameReport NodeCore::skip(const FrameStamp& at, const std::string& reason) {
  return s_->answer(s_->pipeline->runner->skip(cbostm::StreamFrameInfo{at.key, at.stamp, s_->config.robot, {}, {}}, reason), at);
}

std::string NodeCore::reload() {
  if (mtime_of(s_->config.site) != s_->pipeline->site_mtime) {
    // Marked as seen first: a broken site file is reported once, not at every check.
    s_->pipeline->site_mtime = mtime_of(s_->config.site);
    auto next = s_->load();
    s_->pipeline = std::move(next);
    return fmt::format("site file {} re-read: {} objects, {} templates", s_->config.site.string(),
                       s_->pipeline->site.objects.size(), template_count());
  }
  if (s_->pipeline->runner->refresh_templates()) return fmt::format("templates re-read: {}", template_count());
  return {};
}

}  // namespace cbostm_node
