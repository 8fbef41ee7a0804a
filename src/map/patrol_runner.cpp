#include <cbostm/map/patrol_runner.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/io/depth_image.hpp>
#include <cbostm/io/frame_io.hpp>
#include <cbostm/match/load_frame.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <system_error>

namespace cbostm {

const char* to_string(PatrolOutcome::Status s) {
  switch (s) {
    case PatrolOutcome::Status::processed: return "processed";
    case PatrolOutcome::Status::skipped: return "skipped";
    case PatrolOutcome::Status::already_in_map: return "already_in_map";
  }
  return "?";
}

std::string patrol_frame_key(const std::filesystem::path& frame) {
  return std::filesystem::absolute(frame).lexically_normal().string();
}

namespace {

std::string frame_attempt_subject(const std::string& key, double stamp) {
  return fmt::format("frame {} @ {:.17g}", key, stamp);
}

// A reference file re-recorded in place is a new subject: its earlier deaths do not count.
std::string reference_attempt_subject(const std::filesystem::path& reference) {
  std::error_code size_ec, time_ec;
  const auto size = std::filesystem::file_size(reference, size_ec);
  const auto mtime = std::filesystem::last_write_time(reference, time_ec);
  return fmt::format("reference {} {} {}", patrol_frame_key(reference), size_ec ? 0 : size,
                     time_ec ? 0 : mtime.time_since_epoch().count());
}

}  // namespace

PatrolRunner::PatrolRunner(const Site& site, TemplateStore& store, SemanticMap& map, PatrolConfig config)
    : site_(site), store_(store), map_(map), config_(std::move(config)), detector_(site, config_.clock),
      inspector_(site, store), outbox_(map.outbox_enabled()) {
  map_.transaction([&] { map_.sync_objects(site_); });
  restore_tracks();
  load_references();
}

void PatrolRunner::restore_tracks() {
  auto saved = map_.load_tracks();
  for (const ObjectSpec& o : site_.objects) {
    const auto it = saved.find(o.id);
    detector_.restore(o.id, it == saved.end() ? ObjectTrack{} : std::move(it->second));
  }
}

bool PatrolRunner::refresh_templates() {
  if (!inspector_.refresh()) return false;  // recomputes the `auto` thresholds from the new templates
  load_references();
  return true;
}

void PatrolRunner::load_references() {
  for (const Template& t : store_.all()) {
    if (t.reference.empty()) continue;
    const ObjectSpec* spec = site_.find_object(t.object_id);
    if (!spec) continue;
    const std::string subject = reference_attempt_subject(t.reference);
    if (!references_seen_.insert(subject + "\n" + spec->id).second) continue;  // this version is known
    std::string why;
    if (std::error_code ec; !std::filesystem::is_regular_file(t.reference, ec)) {
      why = fmt::format("reference {}: not a regular file{}", t.reference.string(), ec ? ": " + ec.message() : std::string());
    } else if (const int died = map_.attempts(subject); died >= kMaxAttempts) {
      why = fmt::format("reference {}: refused: the process died while reading it {} times; record it again",
                        t.reference.string(), died);
    } else {
      map_.begin_attempt(subject);
      try {
        inspector_.load_reference(*spec, t);
      } catch (const std::exception& e) {
        why = e.what();
      }
      map_.transaction([&] { map_.end_attempt(subject); });
    }
    if (!why.empty()) inspector_.refuse_reference(t.reference, why);
  }
}

PatrolOutcome PatrolRunner::skip(const std::filesystem::path& frame, double stamp, const std::string& reason) {
  return skip_key(patrol_frame_key(frame), stamp, reason, config_.default_robot);
}

PatrolOutcome PatrolRunner::skip(const StreamFrameInfo& info, const std::string& reason) {
  return skip_key(info.key, info.stamp, reason, info.robot.empty() ? config_.default_robot : info.robot);
}

PatrolOutcome PatrolRunner::skip_key(const std::string& key, double stamp, const std::string& reason,
                                     const std::string& robot) {
  PatrolOutcome out;
  out.status = PatrolOutcome::Status::skipped;
  out.reason = reason;
  out.robot = robot;
  if (map_.has_frame(key, stamp)) {
    out.status = PatrolOutcome::Status::already_in_map;
    return out;
  }
  MapFrame f;
  f.path = key;
  f.stamp = stamp;
  f.robot = robot;  // the robot whose frame it was, as far as it is known (the default one else)
  f.status = "skipped";
  f.reason = reason;
  map_.transaction([&] {
    map_.end_attempt(frame_attempt_subject(key, stamp));
    const std::int64_t frame_id = map_.add_frame(f);
    if (outbox_) (void)map_.queue_frame_message(frame_id, {});
  });
  return out;
}

PatrolOutcome PatrolRunner::process(const PatrolFrameInfo& info) {
  const std::string key = patrol_frame_key(info.path);
  if (map_.has_frame(key, info.stamp)) {
    PatrolOutcome out;
    out.status = PatrolOutcome::Status::already_in_map;
    return out;
  }
  // Committed before the frame is touched: if the process dies on it, the next run knows.
  const std::string attempt = frame_attempt_subject(key, info.stamp);
  if (const int died = map_.attempts(attempt); died >= kMaxAttempts)
    return skip(info.path, info.stamp,
                fmt::format("{}: refused: the process died while reading or classifying it {} times", info.path.string(),
                            died));
  // A FIFO or a device would block the patrol or never end: a hung patrol is not restarted.
  if (std::error_code ec; !std::filesystem::is_regular_file(info.path, ec))
    return skip(info.path, info.stamp,
                fmt::format("{}: not a regular file{}", info.path.string(), ec ? ": " + ec.message() : std::string()));
  map_.begin_attempt(attempt);

  std::string robot = !info.robot.empty() ? info.robot : config_.default_robot;
  if (robot.empty()) {
    // "<robot>_<stamp>.pcd" names its robot when the prefix is one of the site's robots.
    const std::string stem = info.path.stem().string();
    const auto cut = stem.find('_');
    if (cut != std::string::npos)
      for (const auto& r : site_.robots)
        if (stem.compare(0, cut, r.name) == 0 && r.name.size() == cut) robot = r.name;
  }
  Frame frame;
  Eigen::Isometry3d W_T_S;
  try {
    // A depth image's camera: camera_info.yaml or camera.json beside it, else the robot's sensor entry.
    frame = load_frame(info.path, DepthInput{}, &site_, robot);
    if (info.base_pose) {
      if (robot.empty())
        throw Error(fmt::format("{}: a base_pose but no robot: its sensor extrinsic is unknown", info.sidecar.string()));
      W_T_S = site_.sensor_pose(robot, *info.base_pose);
    } else {
      if (is_depth_image_path(info.path))
        throw Error(fmt::format("{}: a depth image has no VIEWPOINT: its sidecar needs robot and base_pose",
                                info.path.string()));
      if (!robot.empty() && !site_.robots.empty()) (void)site_.robot(robot);
      W_T_S = frame.W_T_S;
    }
  } catch (const Error& e) {
    return skip(info.path, info.stamp, e.what());
  } catch (const std::exception& e) {  // e.g. std::bad_alloc from a frame claiming too many points
    return skip(info.path, info.stamp, fmt::format("{}: cannot be read: {}", info.path.string(), e.what()));
  }
  return inspect_and_record(frame, W_T_S,
                            {key, info.path.string(), info.stamp, robot, info.truth_object, info.truth_label, attempt});
}

PatrolOutcome PatrolRunner::process(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                    const StreamFrameInfo& info) {
  if (map_.has_frame(info.key, info.stamp)) {
    PatrolOutcome out;
    out.status = PatrolOutcome::Status::already_in_map;
    return out;
  }
  const std::string attempt = frame_attempt_subject(info.key, info.stamp);
  if (const int died = map_.attempts(attempt); died >= kMaxAttempts)
    return skip(info, fmt::format("{}: refused: the process died while classifying it {} times", info.key, died));
  map_.begin_attempt(attempt);
  const std::string robot = info.robot.empty() ? config_.default_robot : info.robot;
  return inspect_and_record(frame, W_T_S,
                            {info.key, info.key, info.stamp, robot, info.truth_object, info.truth_label, attempt});
}

PatrolOutcome PatrolRunner::inspect_and_record(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                               const FrameRecord& rec) {
  const std::string& key = rec.key;
  const std::string& shown = rec.shown;
  const double stamp = rec.stamp;
  const std::string& robot = rec.robot;

  FrameInspection seen_now;
  try {
    seen_now = inspector_.inspect(frame, W_T_S);
  } catch (const std::exception& e) {
    return skip_key(key, stamp, fmt::format("{}: cannot be classified: {}", shown, e.what()), robot);
  }
  if (seen_now.status == FrameInspection::Status::no_templates)
    return skip_key(key, stamp, fmt::format("{}: {}", shown, seen_now.message), robot);
  if (!seen_now.ok()) return skip_key(key, stamp, seen_now.message, robot);
  std::vector<ObjectInspection>& results = seen_now.objects;

  PatrolOutcome out;
  out.robot = robot;
  for (const ObjectInspection& r : results)
    if (r.pose_missing()) out.no_pose.push_back(fmt::format("{}: no pose: {}", r.object_id(), r.pose_reason));
  try {
    map_.transaction([&] {
      out.events.clear();
      map_.end_attempt(rec.attempt);
      MapFrame f;
      f.path = key;
      f.stamp = stamp;
      f.robot = robot;
      const std::int64_t frame_id = map_.add_frame(f);
      for (const ObjectInspection& r : results) {
        const Classification& c = r.match;
        MapObservation o;
        o.frame_id = frame_id;
        o.stamp = stamp;
        o.robot = robot;
        o.object_id = c.object_id;
        o.model = c.model;
        o.label = r.label;
        o.state = r.state;
        o.score = c.score;
        o.runner_up = c.runner_up;
        o.runner_up_score = c.runner_up_score;
        o.rejected = c.rejected;
        o.points = c.points;
        if (!rec.truth_object.empty() && rec.truth_object == c.object_id) o.truth = rec.truth_label;
        o.pose = r.pose;
        if (c.visibility) {
          o.seen_share = c.visibility->seen_share;
          o.hidden_share = c.visibility->hidden_share;
          if (std::isfinite(c.visibility->blocker_depth)) o.blocker_depth = c.visibility->blocker_depth;
        }
        ObjectObservation seen;
        seen.id = map_.add_observation(o);
        seen.object_id = o.object_id;
        seen.stamp = o.stamp;
        seen.robot = robot;
        seen.label = o.label;
        seen.state = o.state;
        if (r.pose) {
          seen.W_T_O = r.pose->W_T_O;
          seen.expected_W_T_O = r.reference_W_T_O;  // where the object belongs
        }
        for (AlertEvent& e : detector_.observe(seen)) {
          (void)map_.apply(e);
          out.events.push_back(std::move(e));
        }
        map_.save_track(c.object_id, detector_.track(c.object_id));
      }
      if (outbox_) (void)map_.queue_frame_message(frame_id, out.events);
    });
  } catch (...) {
    // The detector ran ahead of a transaction that did not commit: take its tracks back from the map.
    restore_tracks();
    throw;
  }
  out.observations = results.size();
  out.objects = std::move(results);
  return out;
}

}  // namespace cbostm
