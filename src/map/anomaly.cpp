#include <cbostm/map/anomaly.hpp>

#include <cbostm/core/error.hpp>
#include <cbostm/core/rotation.hpp>

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ctime>

namespace cbostm {
namespace {

constexpr std::array<const char*, kAnomalyKinds> kKindNames = {"missing", "obstructed", "unexpected_state",
                                                               "moved",   "rotated",    "unknown"};

std::string window_text(const TimeWindow& w) {
  return fmt::format("{:02d}:{:02d}-{:02d}:{:02d}", w.start_minute / 60, w.start_minute % 60, w.end_minute / 60,
                     w.end_minute % 60);
}

bool allows(const std::vector<std::string>& states, const std::string& s) {
  return std::find(states.begin(), states.end(), s) != states.end();
}

}  // namespace

const char* to_string(AnomalyKind k) { return kKindNames[static_cast<std::size_t>(k)]; }

AnomalyKind anomaly_kind_from_string(std::string_view name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i)
    if (name == kKindNames[i]) return static_cast<AnomalyKind>(i);
  throw Error(fmt::format("'{}' is not a kind of anomaly (known: {})", name, fmt::join(kKindNames, ", ")));
}

const char* to_string(AlertEvent::Type t) { return t == AlertEvent::Type::raised ? "raised" : "cleared"; }

int LocalClock::minute_of_day(double unix_seconds) const {
  const auto secs = static_cast<std::int64_t>(std::floor(unix_seconds));
  if (utc_offset_minutes) {
    const std::int64_t local = secs + std::int64_t{*utc_offset_minutes} * 60;
    const std::int64_t in_day = ((local % 86400) + 86400) % 86400;
    return static_cast<int>(in_day / 60);
  }
  const std::time_t t = static_cast<std::time_t>(secs);
  std::tm tm{};
  localtime_r(&t, &tm);
  return tm.tm_hour * 60 + tm.tm_min;
}

std::vector<Finding> assess(const ObjectSpec& object, const ObjectObservation& obs,
                            const std::optional<Eigen::Isometry3d>& reference, int minute_of_day) {
  std::vector<Finding> out;
  const std::optional<Expectation>& e = object.expect;
  // The state rules hold inside the windows (always when none are given); missing, obstructed and
  // unknown are anomalies at any time unless the expected states name them.
  bool in_window = !e || e->during.empty();
  std::string window;
  if (e)
    for (const auto& w : e->during)
      if (w.contains(minute_of_day)) {
        in_window = true;
        window = window_text(w);
        break;
      }
  const std::vector<std::string> none;
  const std::vector<std::string>& allowed = (e && in_window) ? e->states : none;
  const std::string expected = allowed.empty() ? "" : fmt::format("{}", fmt::join(allowed, " or "));
  const std::string when = window.empty() ? "" : " during " + window;

  bool in_order = false;
  if (obs.label == "unknown") {
    out.push_back({AnomalyKind::unknown, "no template matched"});
  } else if (obs.state == "missing" && !allows(allowed, "missing")) {
    out.push_back({AnomalyKind::missing, fmt::format("state missing (label {})", obs.label)});
  } else if (obs.state == "obstructed" && !allows(allowed, "obstructed")) {
    out.push_back({AnomalyKind::obstructed, fmt::format("state obstructed (label {})", obs.label)});
  } else if (!allowed.empty() && !allows(allowed, obs.state)) {
    out.push_back({AnomalyKind::unexpected_state,
                   fmt::format("state {} (label {}), expected {}{}", obs.state, obs.label, expected, when)});
  } else {
    in_order = true;
  }
  // A pose only says something about an object that is there and in an expected state; a hinged
  // object's pose is its opening (a turn about the hinge), which is a state, not a displacement.
  if (in_order && e && !object.hinge && obs.W_T_O && reference) {
    if (e->position_tolerance) {
      const double d = (obs.W_T_O->translation() - reference->translation()).norm();
      if (d > *e->position_tolerance)
        out.push_back({AnomalyKind::moved, fmt::format("moved {:.3f} m (tolerance {:.3f} m)", d, *e->position_tolerance)});
    }
    if (e->rotation_tolerance) {
      const double a = rotation_angle_deg(reference->linear(), obs.W_T_O->linear());
      if (a > *e->rotation_tolerance)
        out.push_back(
            {AnomalyKind::rotated, fmt::format("turned {:.1f} deg (tolerance {:.1f} deg)", a, *e->rotation_tolerance)});
    }
  }
  return out;
}

AnomalyDetector::AnomalyDetector(const Site& site, LocalClock clock) : site_(site), clock_(clock) {}

ObjectTrack AnomalyDetector::track(const std::string& object_id) const {
  const auto it = tracks_.find(object_id);
  return it == tracks_.end() ? ObjectTrack{} : it->second;
}

void AnomalyDetector::restore(const std::string& object_id, ObjectTrack track) {
  (void)site_.object(object_id);
  tracks_[object_id] = std::move(track);
}

void AnomalyDetector::set_reference(const std::string& object_id, const Eigen::Isometry3d& W_T_O) {
  (void)site_.object(object_id);
  tracks_[object_id].reference = W_T_O;
}

std::vector<AlertEvent> AnomalyDetector::observe(const ObjectObservation& obs) {
  const ObjectSpec& object = site_.object(obs.object_id);
  ObjectTrack& track = tracks_[obs.object_id];
  if (obs.expected_W_T_O && !object.hinge) track.reference = *obs.expected_W_T_O;
  const std::vector<Finding> findings = assess(object, obs, track.reference, clock_.minute_of_day(obs.stamp));
  const bool state_in_order = std::none_of(findings.begin(), findings.end(), [](const Finding& f) {
    return f.kind != AnomalyKind::moved && f.kind != AnomalyKind::rotated;
  });
  const bool pose_counts = state_in_order && obs.W_T_O && !object.hinge;
  if (pose_counts && !track.reference) track.reference = *obs.W_T_O;
  const int confirm = object.expect ? object.expect->confirm : Expectation{}.confirm;

  std::vector<AlertEvent> events;
  for (std::size_t i = 0; i < kAnomalyKinds; ++i) {
    const auto kind = static_cast<AnomalyKind>(i);
    const bool pose_kind = kind == AnomalyKind::moved || kind == AnomalyKind::rotated;
    // Without a pose (or with the object not in order, or hinged) a pose kind is neither shown nor refuted.
    if (pose_kind && !pose_counts) continue;
    const auto f = std::find_if(findings.begin(), findings.end(), [&](const Finding& x) { return x.kind == kind; });
    const bool shows = f != findings.end();
    KindTrack& k = track.kinds[i];
    if (shows == k.open) {  // nothing towards a change: a noisy frame in between resets the count
      k.streak = 0;
      k.evidence.clear();
      k.detail.clear();
      continue;
    }
    if (k.streak == 0) k.detail = shows ? f->detail : fmt::format("state {} (label {})", obs.state, obs.label);
    ++k.streak;
    k.evidence.push_back(obs.id);
    if (k.streak < confirm) continue;
    AlertEvent ev;
    ev.type = shows ? AlertEvent::Type::raised : AlertEvent::Type::cleared;
    ev.object_id = obs.object_id;
    ev.kind = kind;
    ev.stamp = obs.stamp;
    ev.robot = obs.robot;
    ev.state = obs.state;
    ev.detail = std::move(k.detail);
    ev.evidence = std::move(k.evidence);
    events.push_back(std::move(ev));
    k.open = shows;
    k.streak = 0;
    k.evidence.clear();
    k.detail.clear();
  }
  return events;
}

}  // namespace cbostm
