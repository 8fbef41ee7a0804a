#include <cbostm/patrol_runner.hpp>

#include <cbostm/error.hpp>
#include <cbostm/io.hpp>

#include <fmt/core.h>

#include <algorithm>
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
    : site_(site), store_(store), map_(map), config_(std::move(config)), detector_(site, config_.clock) {
  classifier_.emplace(site_, store_);
  map_.transaction([&] { map_.sync_objects(site_); });
  restore_tracks();
}

void PatrolRunner::restore_tracks() {
  auto saved = map_.load_tracks();
  for (const ObjectSpec& o : site_.objects) {
    const auto it = saved.find(o.id);
    detector_.restore(o.id, it == saved.end() ? ObjectTrack{} : std::move(it->second));
  }
}

bool PatrolRunner::refresh_templates() {
  if (!store_.refresh(site_)) return false;
  classifier_.emplace(site_, store_);  // recomputes the `auto` thresholds from the new templates
  return true;
}

std::optional<Eigen::Isometry3d> PatrolRunner::estimate_pose(Classification& c, const ObjectSpec& spec,
                                                             const Frame& frame, const Eigen::Isometry3d& W_T_S,
                                                             std::string& why) {
  why.clear();
  if (c.rejected) return std::nullopt;  // none of the object's known shapes: nothing to fit a reference to
  // The reference of the winning label, else only one of a label with the same state (not any, as
  // classify does: a missing extinguisher's wall fits the present one's reference well enough to
  // give a pose). Handed over alone, so the pose it stands for is known.
  const std::vector<const Template*> templates = store_.for_object(spec.id);
  const Template* chosen = ObjectPoser::choose_reference(spec, c.best_match, templates, ReferenceFallback::same_state);
  if (!chosen) {
    const auto has_reference = [](const Template* t) { return !t->reference.empty(); };
    if (spec.hinge && std::any_of(templates.begin(), templates.end(), has_reference))
      why = fmt::format("no reference of '{}' (the closed leaf) recorded", spec.labels.front());
    return std::nullopt;
  }
  why = load_reference(spec, *chosen);
  if (!why.empty()) return std::nullopt;
  try {
    why = poser_.attach(c, spec, {chosen}, frame, W_T_S);
    if (why.empty()) return poser_.reference_pose(spec, *chosen);
  } catch (const std::exception& e) {
    why = e.what();
  }
  c.pose.reset();
  return std::nullopt;
}

std::string PatrolRunner::load_reference(const ObjectSpec& spec, const Template& t) {
  const std::string subject = reference_attempt_subject(t.reference);
  const auto known = references_.find(subject + "\n" + spec.id);
  if (known != references_.end()) return known->second;
  std::string why;
  if (std::error_code ec; !std::filesystem::is_regular_file(t.reference, ec)) {
    why = fmt::format("reference {}: not a regular file{}", t.reference.string(), ec ? ": " + ec.message() : std::string());
  } else if (const int died = map_.attempts(subject); died >= kMaxAttempts) {
    why = fmt::format("reference {}: refused: the process died while reading it {} times; record it again",
                      t.reference.string(), died);
  } else {
    map_.begin_attempt(subject);
    try {
      (void)poser_.reference_pose(spec, t);
    } catch (const std::exception& e) {
      why = e.what();
    }
    map_.transaction([&] { map_.end_attempt(subject); });
  }
  references_[subject + "\n" + spec.id] = why;
  return why;
}

PatrolOutcome PatrolRunner::skip(const std::filesystem::path& frame, double stamp, const std::string& reason) {
  PatrolOutcome out;
  out.status = PatrolOutcome::Status::skipped;
  out.reason = reason;
  const std::string key = patrol_frame_key(frame);
  if (map_.has_frame(key, stamp)) {
    out.status = PatrolOutcome::Status::already_in_map;
    return out;
  }
  MapFrame f;
  f.path = key;
  f.stamp = stamp;
  f.status = "skipped";
  f.reason = reason;
  map_.transaction([&] {
    map_.end_attempt(frame_attempt_subject(key, stamp));
    (void)map_.add_frame(f);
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
    frame = read_frame(info.path);
    if (info.base_pose) {
      if (robot.empty())
        throw Error(fmt::format("{}: a base_pose but no robot: its sensor extrinsic is unknown", info.sidecar.string()));
      W_T_S = *info.base_pose * site_.robot(robot).R_T_S;
    } else {
      if (!robot.empty() && !site_.robots.empty()) (void)site_.robot(robot);
      W_T_S = frame.W_T_S;
    }
  } catch (const Error& e) {
    return skip(info.path, info.stamp, e.what());
  } catch (const std::exception& e) {  // e.g. std::bad_alloc from a frame claiming too many points
    return skip(info.path, info.stamp, fmt::format("{}: cannot be read: {}", info.path.string(), e.what()));
  }

  std::vector<Classification> results;
  try {
    results = classifier_->classify(frame, W_T_S);
  } catch (const std::exception& e) {
    return skip(info.path, info.stamp, fmt::format("{}: cannot be classified: {}", info.path.string(), e.what()));
  }
  if (results.empty()) {
    const bool any_templates = !store_.all().empty();
    return skip(info.path, info.stamp,
                any_templates ? fmt::format("{}: no object in view (fewer than min_area_points points in every area "
                                            "that has templates)",
                                            info.path.string())
                              : fmt::format("{}: no templates in {} for any object", info.path.string(),
                                            store_.dir().string()));
  }

  PatrolOutcome out;
  out.robot = robot;
  std::vector<std::optional<Eigen::Isometry3d>> expected(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    std::string why;
    expected[i] = estimate_pose(results[i], site_.object(results[i].object_id), frame, W_T_S, why);
    if (!why.empty()) out.no_pose.push_back(fmt::format("{}: no pose: {}", results[i].object_id, why));
  }
  try {
    map_.transaction([&] {
      out.events.clear();
      map_.end_attempt(attempt);
      MapFrame f;
      f.path = key;
      f.stamp = info.stamp;
      f.robot = robot;
      const std::int64_t frame_id = map_.add_frame(f);
      for (std::size_t i = 0; i < results.size(); ++i) {
        const Classification& c = results[i];
        const ObjectSpec& spec = site_.object(c.object_id);
        MapObservation o;
        o.frame_id = frame_id;
        o.stamp = info.stamp;
        o.robot = robot;
        o.object_id = c.object_id;
        o.model = c.model;
        o.label = c.label;
        o.state = spec.state_of(c.label);
        o.score = c.score;
        o.runner_up = c.runner_up;
        o.runner_up_score = c.runner_up_score;
        o.rejected = c.rejected;
        o.points = c.points;
        if (info.truth_object == c.object_id) o.truth = info.truth_label;
        o.pose = c.pose;
        ObjectObservation seen;
        seen.id = map_.add_observation(o);
        seen.object_id = o.object_id;
        seen.stamp = o.stamp;
        seen.robot = robot;
        seen.label = o.label;
        seen.state = o.state;
        if (c.pose) seen.W_T_O = c.pose->W_T_O;
        seen.expected_W_T_O = expected[i];
        for (AlertEvent& e : detector_.observe(seen)) {
          (void)map_.apply(e);
          out.events.push_back(std::move(e));
        }
        map_.save_track(c.object_id, detector_.track(c.object_id));
      }
    });
  } catch (...) {
    // The detector ran ahead of a transaction that did not commit: take its tracks back from the map.
    restore_tracks();
    throw;
  }
  out.observations = results.size();
  return out;
}

}  // namespace cbostm
