#include <cbostm/patrol_runner.hpp>

#include <cbostm/error.hpp>
#include <cbostm/io.hpp>

#include <fmt/core.h>

#include <algorithm>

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
  try {
    why = poser_.attach(c, spec, {chosen}, frame, W_T_S);
    if (why.empty()) return poser_.reference_pose(spec, *chosen);
  } catch (const Error& e) {
    why = e.what();
  }
  c.pose.reset();
  return std::nullopt;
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
  map_.transaction([&] { (void)map_.add_frame(f); });
  return out;
}

PatrolOutcome PatrolRunner::process(const PatrolFrameInfo& info) {
  const std::string key = patrol_frame_key(info.path);
  if (map_.has_frame(key, info.stamp)) {
    PatrolOutcome out;
    out.status = PatrolOutcome::Status::already_in_map;
    return out;
  }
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
  }

  std::vector<Classification> results = classifier_->classify(frame, W_T_S);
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
