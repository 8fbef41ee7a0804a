#include <cbostm/inspector.hpp>

#include <cbostm/core/error.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <map>
#include <utility>

namespace cbostm {

const char* to_string(PoseStatus s) {
  switch (s) {
    case PoseStatus::no_reference: return "no_reference";
    case PoseStatus::not_tried: return "not_tried";
    case PoseStatus::found: return "found";
    case PoseStatus::not_found: return "not_found";
  }
  return "?";
}

struct Inspector::State {
  // Owned when the inspector loaded them itself or was handed templates; else the caller's.
  std::unique_ptr<Site> own_site;
  std::unique_ptr<TemplateStore> own_store;
  std::vector<Template> own_templates;
  const Site* site = nullptr;
  TemplateStore* store = nullptr;
  std::optional<SiteClassifier> classifier;
  ObjectPoser poser;
  std::map<std::filesystem::path, std::string> refused;  // reference file -> why it is not fitted
};

Inspector::Inspector(const std::filesystem::path& site_file, const std::filesystem::path& templates_dir)
    : s_(std::make_unique<State>()) {
  s_->own_site = std::make_unique<Site>(load_site(site_file));
  s_->own_store = std::make_unique<TemplateStore>(templates_dir);
  s_->site = s_->own_site.get();
  s_->store = s_->own_store.get();
  s_->classifier.emplace(*s_->site, *s_->store);
}

Inspector::Inspector(const Site& site, TemplateStore& store) : s_(std::make_unique<State>()) {
  s_->site = &site;
  s_->store = &store;
  s_->classifier.emplace(site, store);
}

Inspector::Inspector(const Site& site, std::vector<Template> templates) : s_(std::make_unique<State>()) {
  s_->site = &site;
  s_->own_templates = std::move(templates);
  std::vector<const Template*> all;
  for (const Template& t : s_->own_templates) all.push_back(&t);
  s_->classifier.emplace(site, all);
}

Inspector::~Inspector() = default;
Inspector::Inspector(Inspector&&) noexcept = default;

const Site& Inspector::site() const { return *s_->site; }
const SiteClassifier& Inspector::classifier() const { return *s_->classifier; }
std::filesystem::path Inspector::templates_dir() const { return s_->store ? s_->store->dir() : std::filesystem::path(); }

bool Inspector::refresh() { return s_->classifier->refresh(); }

void Inspector::load_reference(const ObjectSpec& object, const Template& t) const {
  (void)s_->poser.reference_pose(object, t);
}

void Inspector::refuse_reference(const std::filesystem::path& reference, std::string reason) {
  s_->refused[reference] = std::move(reason);
}

namespace {

// The pose of one object per the one pose policy (PoseStatus), and the label of its opening.
void attach_pose(ObjectInspection& r, const ObjectSpec& object, const ObjectMatcher& matcher, const ObjectPoser& poser,
                 const std::map<std::filesystem::path, std::string>& refused, const FrameView& frame,
                 const Eigen::Isometry3d& W_T_S) {
  const auto& templates = matcher.templates();
  const bool any_reference =
      std::any_of(templates.begin(), templates.end(), [](const Template* t) { return !t->reference.empty(); });
  if (!any_reference) return;  // PoseStatus::no_reference
  r.pose_status = PoseStatus::not_tried;
  if (r.match.rejected) {
    r.pose_reason = "the match was rejected: none of the known shapes to fit a reference to";
    return;
  }
  const Template* chosen = ObjectPoser::choose_reference(object, r.match.best_match, templates);
  if (!chosen && object.hinge) {  // every opening is measured from the closed leaf: it is missing
    r.pose_status = PoseStatus::not_found;
    r.pose_reason = fmt::format("no reference of '{}' (the closed leaf) recorded", object.labels.front());
    return;
  }
  if (!chosen) {
    r.pose_reason = fmt::format("no reference of a '{}' state recorded", object.state_of(r.match.best_match));
    return;
  }
  if (const auto bad = refused.find(chosen->reference); bad != refused.end()) {
    r.pose_status = PoseStatus::not_found;
    r.pose_reason = bad->second;
    return;
  }
  try {
    r.reference_W_T_O = poser.reference_pose(object, *chosen);
    PoseAttempt a = poser.estimate(object, *chosen, frame, W_T_S);
    if (!a.pose) {
      r.pose_status = PoseStatus::not_found;
      r.pose_reason = std::move(a.reason);
      return;
    }
    r.pose_status = PoseStatus::found;
    r.pose = std::move(a.pose);
  } catch (const std::exception& e) {  // an unreadable reference costs this pose, not the frame
    r.pose_status = PoseStatus::not_found;
    r.pose_reason = e.what();
    return;
  }
  // A measured opening tells 6 deg ajar from 12 deg where cells of 20 cm cannot (docs/pose.md).
  if (object.label_from_opening() && r.pose->angle_deg)
    if (const auto label = object.hinge->label_at(*r.pose->angle_deg)) {
      r.label_from_angle = true;
      r.label = *label;
      r.state = object.state_of(r.label);
    }
}

}  // namespace

FrameInspection Inspector::inspect(const FrameView& frame, const Eigen::Isometry3d& W_T_S,
                                   const InspectOptions& options) const {
  const Site& site = *s_->site;
  const SiteClassifier& classifier = *s_->classifier;
  FrameInspection out;
  const auto where = [&] { return s_->store ? s_->store->dir().string() : std::string("the templates given"); };
  if (options.object) {
    const ObjectSpec& only = site.object(*options.object);  // throws for an id the site does not know
    if (!classifier.matcher(only.id)) {
      out.status = FrameInspection::Status::no_templates;
      out.message = fmt::format("{}: no templates of object '{}'", where(), only.id);
      return out;
    }
  } else if (classifier.template_count() == 0) {
    out.status = FrameInspection::Status::no_templates;
    out.message = fmt::format("{}: no templates of any object of {}", where(), site.path.string());
    return out;
  }
  const std::vector<Classification> found = classifier.classify(frame, W_T_S, options.object);
  if (found.empty()) {
    out.status = FrameInspection::Status::nothing_in_view;
    out.message = fmt::format("{}: no object in view (fewer than min_area_points points in every area that has "
                              "templates)",
                              frame.source.empty() ? std::string_view("frame") : frame.source);
    return out;
  }
  const Eigen::Isometry3d& pose_W_T_S = options.pose_W_T_S ? *options.pose_W_T_S : W_T_S;
  for (const Classification& c : found) {
    ObjectInspection r;
    r.match = c;
    const ObjectSpec& object = site.object(c.object_id);
    r.label = c.label;
    r.state = object.state_of(c.label);
    attach_pose(r, object, *classifier.matcher(c.object_id), s_->poser, s_->refused, frame, pose_W_T_S);
    out.objects.push_back(std::move(r));
  }
  return out;
}

FrameInspection Inspector::inspect(const FrameView& frame, const InspectOptions& options) const {
  if (!frame.W_T_S)
    throw Error(fmt::format("{}: the frame carries no sensor pose; give W_T_S",
                            frame.source.empty() ? std::string_view("frame") : frame.source));
  return inspect(frame, *frame.W_T_S, options);
}

}  // namespace cbostm
